#include "app/frame_source.h"

#include "app/ink_params.h"
#include "common/error.h"
#include "motion/vectors.h"
#include "sim/pigment/palette_fit.h"
#include "sim/pigment/pigments.h"

#include <OpenImageIO/strutil.h>

namespace inkplay::app {

using OIIO::Strutil::fmt::format;

namespace {
/// Colour values above 1 in the working space: brighter than the paper, which the
/// stamp clips (C = 1 - R >= 0).
long long count_above_one(const std::array<image::Plane, 3>& rgb)
{
    long long n = 0;
    for (const auto& plane : rgb)
        for (int y = 0; y < plane.height(); ++y) {
            const float* row = plane.row(y);
            for (int x = 0; x < plane.width(); ++x)
                n += row[x] > 1.f;
        }
    return n;
}

/// The vectors' channels, in the order decode() takes them.
std::vector<std::string> channel_list(const motion::Channels& ch)
{
    std::vector<std::string> names = {ch.x, ch.y};
    if (ch.reverse) {
        names.push_back(ch.reverse->first);
        names.push_back(ch.reverse->second);
    }
    return names;
}
}  // namespace

std::vector<std::string> FrameSource::Vectors::names(const std::string& file) const
{
    if (!channels)
        channels = motion::find_channels(convention, io::read_header(file).channels, file);
    return channel_list(*channels);
}

std::string FrameSource::Vectors::file_for(const std::string& input, int number) const
{
    return sequence ? sequence->file_for(number) : input;
}

FrameSource::FrameSource(const config::ParamSet& params, const color::ColorPipeline& colour)
    : m_colour(colour), m_params(params), m_direction(art::direction_of(params)),
      m_input_space(params.text("inputColorSpace")),
      m_steps_per_frame(int(params.integer("stepsPerFrame"))), m_motion_margin(float(params.real("motionMargin")))
{
    m_read.layer = params.text("inputLayer");
    m_read.part = int(params.integer("inputPart"));
    m_palette = palette(params);
    auto vectors = [&](const std::string& prefix) -> std::optional<Vectors> {
        auto c = motion::convention_of(params, prefix);
        if (!c)
            return std::nullopt;
        Vectors v{*c, std::nullopt, std::nullopt};
        if (!c->sequence.empty())
            v.sequence = io::parse_input(c->sequence);
        return v;
    };
    if (follows(params))
        m_motion = vectors("motion");
    m_velocity = vectors("velocity");
    for (const art::ChannelRef& c : m_direction.channels())
        if (!c.sequence.empty() && !m_direction_sequences.count(c.sequence))
            m_direction_sequences.emplace(c.sequence, io::parse_input(c.sequence));
}

const std::vector<std::string>& FrameSource::pigment_channels(const std::string& file) const
{
    static const std::vector<std::string> none;
    if (!m_palette)
        return none;
    std::lock_guard lock(m_channels_mutex);
    if (!m_pigment_channels) {
        const io::FrameHeader header = io::read_header(file, m_read);
        std::vector<std::string> channels(m_palette->pigments.size());
        bool any = false;
        for (const std::string& name : header.channels) {
            if (name.rfind("pigment.", 0) != 0)
                continue;
            const std::string key = sim::pigment_key(name.substr(8));
            size_t i = 0;
            while (i < channels.size() && m_palette->pigments[i].name != key)
                ++i;
            if (i == channels.size())
                throw Error(ErrorKind::config, file + ": channel " + name + " names no pigment of the palette (pigments = "
                                                   + m_params.text("pigments") + ")");
            channels[i] = name;
            any = true;
        }
        m_pigment_channels = any ? channels : std::vector<std::string>{};
    }
    return *m_pigment_channels;
}

std::vector<std::string> FrameSource::direction_names(const std::string& file) const
{
    if (m_direction.empty())
        return {};
    std::lock_guard lock(m_channels_mutex);
    if (!m_direction_channels) {
        const io::FrameHeader header = io::read_header(file, m_read);
        std::vector<std::string> names;
        for (const art::ChannelRef& c : m_direction.channels())
            if (c.sequence.empty())
                names.push_back(art::find_channel(c.channel, header.channels, file));
        std::vector<std::string> ranks;
        if (m_direction.uses_cryptomatte()) {
            const auto found = art::parse_cryptomattes(header.cryptomatte, file);
            ranks = art::rank_channels(art::choose_cryptomatte(found, m_direction.cryptomatte, file), header.channels,
                                       file);
        }
        m_direction_channels = std::move(names);
        m_rank_channels = std::move(ranks);
    }
    std::vector<std::string> all = *m_direction_channels;
    all.insert(all.end(), m_rank_channels->begin(), m_rank_channels->end());
    return all;
}

void FrameSource::direct(const std::string& path, io::RawFrame& raw, size_t first, int number,
                         sim::FramePixels& pixels) const
{
    if (m_direction.empty())
        return;
    art::FrameMattes frame;
    size_t next = first;
    for (const art::ChannelRef& c : m_direction.channels())
        if (c.sequence.empty())
            frame.channels[c] = std::move(raw.extra[next++]);
    for (size_t i = next; i < raw.extra.size(); ++i)
        frame.ranks.push_back(std::move(raw.extra[i]));
    std::vector<art::CryptomatteHeader> found;
    if (m_direction.uses_cryptomatte()) {
        found = art::parse_cryptomattes(raw.cryptomatte, path);
        frame.cryptomatte = &art::choose_cryptomatte(found, m_direction.cryptomatte, path);
    }
    // Channels of separate sequences: their frame of the same number.
    std::map<std::string, std::vector<std::string>> wanted;
    for (const art::ChannelRef& c : m_direction.channels())
        if (!c.sequence.empty())
            wanted[c.sequence].push_back(c.channel);
    for (const auto& [pattern, channels] : wanted) {
        const io::InputSpec& seq = m_direction_sequences.at(pattern);
        const std::string file = seq.file_for(number);
        io::ReadOptions options;
        options.width = raw.width;
        options.height = raw.height;
        options.extra_only = true;
        const io::FrameHeader header = io::read_header(file, options);
        for (const std::string& c : channels)
            options.extra_channels.push_back(art::find_channel(c, header.channels, file));
        io::RawFrame read = io::read_frame(file, options);
        for (size_t i = 0; i < channels.size(); ++i)
            frame.channels[{pattern, channels[i]}] = std::move(read.extra[i]);
    }
    art::give(art::resolve(m_direction, m_params, frame, raw.width, raw.height), pixels);
}

sim::FrameVectors FrameSource::read_vectors(const Vectors& v, const std::string& input, int number, int width,
                                            int height, io::RawFrame* raw, size_t first) const
{
    const std::string file = v.file_for(input, number);
    std::vector<sim::Plane> planes;
    std::optional<sim::Plane> alpha;
    if (raw && !v.sequence) {  // read with the frame
        for (size_t i = first; i < first + channel_list(*v.channels).size(); ++i)
            planes.push_back(std::move(raw->extra[i]));
        if (raw->alpha)
            alpha = *raw->alpha;
    } else {
        io::ReadOptions options;
        options.width = width;
        options.height = height;
        options.part = v.sequence ? 0 : m_read.part;
        options.extra_only = true;
        {
            std::lock_guard lock(m_channels_mutex);
            options.extra_channels = v.names(file);
        }
        if (v.convention.premultiplied)
            options.extra_channels.push_back("A");
        io::RawFrame vectors = io::read_frame(file, options);
        if (v.convention.premultiplied) {
            alpha = std::move(vectors.extra.back());
            vectors.extra.pop_back();
        }
        planes = std::move(vectors.extra);
    }
    return motion::decode(std::move(planes), *v.channels, v.convention, alpha ? &*alpha : nullptr);
}

sim::FramePixels FrameSource::read(const std::string& path, int number, int width, int height) const
{
    io::ReadOptions options = m_read;
    options.width = width;
    options.height = height;
    // Vectors kept in the input frames are read with them, after its other channels.
    size_t motion_first = 0, velocity_first = 0;
    for (auto [v, first] : {std::pair{&m_motion, &motion_first}, {&m_velocity, &velocity_first}})
        if (*v && !(*v)->sequence) {
            std::lock_guard lock(m_channels_mutex);
            const auto names = (*v)->names(path);
            *first = options.extra_channels.size();
            options.extra_channels.insert(options.extra_channels.end(), names.begin(), names.end());
        }
    // A frame's own pigment amounts (pigment.<name>), which win over its colour's fit.
    const size_t pigment_first = options.extra_channels.size();
    const std::vector<std::string>& pigments = pigment_channels(path);
    for (const std::string& name : pigments)
        if (!name.empty())
            options.extra_channels.push_back(name);
    const size_t direction_first = options.extra_channels.size();
    for (const std::string& name : direction_names(path))
        options.extra_channels.push_back(name);
    io::RawFrame raw = io::read_frame(path, options);
    // Pigments are mixed in the display-referred working space (thesis eq. 5-6).
    const std::string from = m_colour.input_space(m_input_space, path, raw.chromaticities).space;
    m_colour.convert({&raw.rgb[0], &raw.rgb[1], &raw.rgb[2]}, from, m_colour.working_space());
    sim::FramePixels pixels;
    if (m_motion) {
        pixels.motion = read_vectors(*m_motion, path, number, raw.width, raw.height, &raw, motion_first);
        if (raw.alpha)
            motion::extend_into_empty(*pixels.motion, *raw.alpha, m_motion_margin);
    }
    if (m_velocity) {
        sim::Field v = motion::velocity_of(read_vectors(*m_velocity, path, number, raw.width, raw.height, &raw,
                                                        velocity_first));
        for (sim::Plane* p : {&v.dx, &v.dy})  // sites per frame -> per step
            for (int y = 0; y < p->height(); ++y)
                for (int x = 0; x < p->width(); ++x)
                    p->at(x, y) /= float(m_steps_per_frame);
        pixels.velocity = std::array<sim::Plane, 2>{std::move(v.dx), std::move(v.dy)};
    }
    direct(path, raw, direction_first, number, pixels);
    pixels.clipped = count_above_one(raw.rgb);
    pixels.rgb = std::move(raw.rgb);
    pixels.alpha = std::move(raw.alpha);
    pixels.water = std::move(raw.water);
    pixels.glue = std::move(raw.glue);
    for (size_t i = 0, next = pigment_first; i < pigments.size(); ++i)
        pixels.pigments.push_back(pigments[i].empty() ? sim::Plane(raw.width, raw.height) : std::move(raw.extra[next++]));
    return pixels;
}

sim::FrameVectors FrameSource::read_motion(const std::string& path, int number, int width, int height) const
{
    // The whole frame, as the uninterrupted run read it: the vectors around its content
    // follow its alpha (extend_into_empty).
    sim::FramePixels pixels = read(path, number, width, height);
    if (!pixels.motion)
        throw Error(ErrorKind::internal, "read_motion without motion vectors");
    return std::move(*pixels.motion);
}

FrameSource::InputDescription FrameSource::describe_input(const std::string& path, int number) const
{
    const io::FrameHeader header = io::read_header(path, m_read);
    const auto choice = m_colour.input_space(m_input_space, path, header.chromaticities);
    InputDescription out{choice.space, choice.why, header.layer, {}, {}, {}};
    for (auto [v, what] : {std::pair{&m_motion, "motion"}, {&m_velocity, "velocity"}})
        if (*v) {
            std::lock_guard lock(m_channels_mutex);
            (*v)->names((*v)->file_for(path, number));
            out.vectors.push_back(std::string(what) + ": " + motion::describe((*v)->convention, *(*v)->channels));
        }
    for (const std::string& line : m_direction.describe())
        out.direction.push_back("art direction: " + line);
    if (m_direction.uses_cryptomatte()) {
        direction_names(path);  // (checks the Cryptomatte's metadata and layers)
        const auto found = art::parse_cryptomattes(header.cryptomatte, path);
        for (const std::string& name :
             art::unmatched_objects(m_direction, art::choose_cryptomatte(found, m_direction.cryptomatte, path)))
            out.warnings.push_back(format("{}: no object of the Cryptomatte {} is named '{}' (object ...)", path,
                                          m_direction.cryptomatte, name));
    }
    return out;
}

}  // namespace inkplay::app
