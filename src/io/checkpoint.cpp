#include "io/checkpoint.h"

#include "common/error.h"
#include "common/numbers.h"
#include "io/frame_writer.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/hash.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <type_traits>

namespace inkplay::io {

namespace {
/// The pigment transport a checkpoint's state was made by (docs/model.md,
/// "Conservative transport"): a state of another one is refused.
constexpr const char* kTransport = "conservative-links";
}  // namespace

namespace fs = OIIO::Filesystem;
using OIIO::Strutil::fmt::format;

namespace {

[[noreturn]] void invalid(const std::string& path, const std::string& why)
{
    throw Error(ErrorKind::input_corrupt, path + ": not a valid checkpoint: " + why);
}

}  // namespace

namespace {
/// A moving shot's accumulated world map and its lag behind the screen, exactly: each
/// double as its bits in hex (six, then two).
std::string world_text(const sim::Carried& c)
{
    std::string out;
    for (double v : c.world.m)
        out += format("{}{:016x}", out.empty() ? "" : " ", std::bit_cast<std::uint64_t>(v));
    for (double v : c.lag)
        out += format(" {:016x}", std::bit_cast<std::uint64_t>(v));
    return out;
}

/// The world map and the lag (0 in a checkpoint written before the lag was kept: its
/// carries were all bilinear).
struct CarriedPlace {
    sim::Affine world;
    double lag[2] = {0, 0};
};
std::optional<CarriedPlace> parse_world(const std::string& text)
{
    const auto fields = OIIO::Strutil::splitsv(text, " ");
    if (fields.size() != 6 && fields.size() != 8)
        return std::nullopt;
    double values[8] = {};
    for (size_t i = 0; i < fields.size(); ++i) {
        std::uint64_t bits = 0;
        const auto [end, ec] = std::from_chars(fields[i].data(), fields[i].data() + fields[i].size(), bits, 16);
        if (ec != std::errc() || end != fields[i].data() + fields[i].size())
            return std::nullopt;
        values[i] = std::bit_cast<double>(bits);
    }
    CarriedPlace place;
    std::copy(values, values + 6, place.world.m);
    place.lag[0] = values[6], place.lag[1] = values[7];
    return place;
}
}  // namespace

std::string previous_checkpoint_name(const std::string& path)
{
    const std::string ext = fs::extension(path);
    return path.substr(0, path.size() - ext.size()) + ".previous" + ext;
}

namespace {

template <typename Plane> unsigned long long hash_rows(const Plane& plane, unsigned long long h)
{
    for (int y = 0; y < plane.height(); ++y)
        h = OIIO::xxhash::XXH64(plane.row(y), size_t(plane.width()) * sizeof(*plane.row(y)), h);
    return h;
}

} // namespace

unsigned long long plane_hash(const image::Plane& plane, unsigned long long seed)
{
    return hash_rows(plane, seed);
}
unsigned long long plane_hash(const image::MaskPlane& plane, unsigned long long seed)
{
    return hash_rows(plane, seed);
}

std::string state_hash(const sim::State& st)
{
    // XXH64 row by row: a few GB/s, so that a 4K state hashes well inside Slurm's
    // KillWait.
    unsigned long long h = 1771;
    sim::for_each_plane(st, [&](const std::string&, const image::Plane& p) { h = plane_hash(p, h); });
    sim::for_each_mask(st, [&](const std::string&, const image::MaskPlane& p) { h = plane_hash(p, h); });
    const long long meta[] = {st.step, st.periodic ? 1 : 0, st.channels.pigments};
    h = OIIO::xxhash::XXH64(meta, sizeof meta, h);
    if (st.carried) {
        h = OIIO::xxhash::XXH64(st.carried->world.m, sizeof st.carried->world.m, h);
        if (st.carried->lag[0] != 0 || st.carried->lag[1] != 0)  // (as before the lag was kept, where none)
            h = OIIO::xxhash::XXH64(st.carried->lag, sizeof st.carried->lag, h);
    }
    return format("xxh64:{:016x}", h);
}

void write_checkpoint(const std::string& path, const sim::State& st, const CheckpointInfo& info)
{
    std::vector<OutputChannel> channels;
    sim::for_each_plane(st, [&](const std::string& name, const image::Plane& p) { channels.push_back({name, &p}); });
    std::vector<image::Plane> masks;  // the masks as floats (exact: 0 or 1)
    size_t mask_count = 0;
    sim::for_each_mask(st, [&](const std::string&, const image::MaskPlane&) { ++mask_count; });
    masks.reserve(mask_count);  // (no reallocation: the channels point into it)
    sim::for_each_mask(st, [&](const std::string& name, const image::MaskPlane& m) {
        image::Plane& p = masks.emplace_back(m.width(), m.height(), image::Plane::Uninitialized{});
        for (int y = 0; y < m.height(); ++y)
            for (int x = 0; x < m.width(); ++x)
                p.at(x, y) = m.at(x, y);
        channels.push_back({name, &p});
    });
    WriteOptions options;
    options.compression = "zip";  // lossless
    options.data_type = "float";
    options.metadata = {{"inkplay:kind", "checkpoint"},
                        {"inkplay:transport", kTransport},
                        {"inkplay:step", std::to_string(info.step)},
                        {"inkplay:next_frame", std::to_string(info.next_frame)},
                        {"inkplay:last_written", info.last_written ? std::to_string(*info.last_written) : ""},
                        {"inkplay:steps_done", std::to_string(info.steps_done)},
                        {"inkplay:pigments", std::to_string(st.channels.pigments)},
                        {"inkplay:alpha_pigment", st.channels.alpha_pigment ? "1" : "0"},
                        {"inkplay:periodic", st.periodic ? "1" : "0"},
                        {"inkplay:carried", st.carried ? world_text(*st.carried) : ""},
                        {"inkplay:params", info.params},
                        {"inkplay:input", info.input},
                        {"inkplay:state_hash", state_hash(st)}};
    // Keep the one it replaces: a crash while writing leaves the previous valid.
    const std::string previous = previous_checkpoint_name(path);
    const std::string staged = path + ".new.exr";
    write_frame_atomic(staged, channels, options);
    if (fs::exists(path) && std::rename(path.c_str(), previous.c_str()) != 0)
        throw Error(ErrorKind::output, previous + ": cannot keep the previous checkpoint");
    if (std::rename(staged.c_str(), path.c_str()) != 0)
        throw Error(ErrorKind::output, path + ": cannot write the checkpoint");
    sync_directory(path);
}

namespace {

/// A checkpoint's metadata as numbers, or the checkpoint is invalid (not an exception
/// that would skip the fallback to the previous one).
struct Metadata {
    const OIIO::ImageSpec& spec;
    const std::string& path;
    long long number(const char* key) const
    {
        const auto v = parse_integer<long long>(spec.get_string_attribute(key, "0"));
        if (!v)
            invalid(path, std::string("its ") + key + " is not a number: '" + std::string(spec.get_string_attribute(key)) + "'");
        return *v;
    }
    int small_number(const char* key) const
    {
        const long long v = number(key);
        if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
            invalid(path, std::string("its ") + key + " is out of range");
        return int(v);
    }
};

/// The checkpoint opened, once it is known to be one this InkPlay can continue.
std::unique_ptr<OIIO::ImageInput> open_checkpoint(const std::string& path)
{
    if (!fs::exists(path))
        throw Error(ErrorKind::input_missing, path + ": no such checkpoint");
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        invalid(path, OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.get_string_attribute("inkplay:kind") != "checkpoint")
        invalid(path, "not written by inkplay --checkpoint-every");
    if (spec.get_string_attribute("inkplay:transport") != kTransport)
        throw Error(ErrorKind::input_corrupt,
                    path + ": written by an InkPlay whose pigment transport did not conserve pigment (a back trace); "
                           "resuming it would finish the shot with another transport than it started with: render "
                           "the shot again from its first frame");
    if (spec.tile_width > 0 || spec.deep)
        invalid(path, "not a scanline checkpoint");
    return in;
}

/// A state laid out as the checkpoint's (the constituents, a moving shot's planes, a
/// palette's washes, a paper of its own), its planes not read yet.
sim::State state_layout(const Metadata& meta)
{
    const OIIO::ImageSpec& spec = meta.spec;
    sim::Channels channels;
    channels.pigments = spec.get_int_attribute("inkplay:pigments", 3);
    if (channels.pigments < 1 || channels.pigments > 64)
        invalid(meta.path, "its pigment count is out of range");
    channels.alpha_pigment = spec.get_string_attribute("inkplay:alpha_pigment", "1") != "0";  // (before: always)
    sim::State st(spec.width, spec.height, channels);
    st.periodic = spec.get_string_attribute("inkplay:periodic") == "1";
    if (const std::string carried = spec.get_string_attribute("inkplay:carried"); !carried.empty()) {
        const auto place = parse_world(carried);
        if (!place)
            invalid(meta.path, "its inkplay:carried is not a world map: '" + carried + "'");
        st.carry_along();
        st.carried->world = place->world;
        st.carried->lag[0] = place->lag[0];
        st.carried->lag[1] = place->lag[1];
    }
    if (spec.channelindex("under.0") >= 0)  // a palette's dried washes (glazing)
        st.layer_washes();
    if (spec.channelindex("own.grain") >= 0) {  // papers per object on a fixed sheet (paper_blend.h)
        st.own_paper.emplace();
        for (image::Plane* p : {&st.own_paper->grain, &st.own_paper->alum, &st.own_paper->pinning,
                                &st.own_paper->relief})
            p->allocate(spec.width, spec.height);
    }
    st.step = meta.number("inkplay:step");
    if (st.step < 0)
        invalid(meta.path, "its step is negative");
    return st;
}

/// Every plane of `st` from its channel, a band of rows at a time, never the whole state
/// interleaved (at 4K that would be ~1 GB more than the run's estimate).
void read_planes(OIIO::ImageInput& in, const std::string& path, sim::State& st)
{
    const OIIO::ImageSpec& spec = in.spec();
    std::vector<std::pair<int, std::function<void(int, const float*, int)>>> targets;
    auto target = [&](const std::string& name, auto& plane) {
        const int c = spec.channelindex(name);
        if (c < 0)
            invalid(path, "no channel " + name);
        targets.push_back({c, [&plane](int y, const float* row, int stride) {
                               using Value = std::remove_reference_t<decltype(plane.at(0, 0))>;  // float, or a 0/1 mask
                               for (int x = 0; x < plane.width(); ++x)
                                   plane.at(x, y) = Value(row[size_t(x) * stride]);
                           }});
    };
    sim::for_each_plane(st, target);
    sim::for_each_mask(st, target);
    constexpr int kBand = 64;
    std::vector<float> band(size_t(spec.width) * kBand * spec.nchannels);
    for (int y0 = 0; y0 < spec.height; y0 += kBand) {
        const int y1 = std::min(spec.height, y0 + kBand);
        if (!in.read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, spec.nchannels, OIIO::TypeFloat, band.data())
            || in.has_error())
            invalid(path, in.geterror());
        for (int y = y0; y < y1; ++y)
            for (auto& [c, put] : targets)
                put(y, band.data() + (size_t(y - y0) * spec.width) * spec.nchannels + c, spec.nchannels);
    }
}

/// Where the shot was, its parameters and its input, from the metadata.
CheckpointInfo checkpoint_info(const Metadata& meta, long long step)
{
    CheckpointInfo info;
    info.step = step;
    info.next_frame = meta.small_number("inkplay:next_frame");
    info.steps_done = meta.small_number("inkplay:steps_done");
    info.params = meta.spec.get_string_attribute("inkplay:params");
    info.input = meta.spec.get_string_attribute("inkplay:input");
    if (const std::string last = meta.spec.get_string_attribute("inkplay:last_written"); !last.empty()) {
        info.last_written = parse_integer<int>(last);
        if (!info.last_written)
            invalid(meta.path, "its inkplay:last_written is not a frame number: '" + last + "'");
    }
    return info;
}

}  // namespace

std::pair<sim::State, CheckpointInfo> read_checkpoint(const std::string& path)
{
    const auto in = open_checkpoint(path);
    const Metadata meta{in->spec(), path};
    sim::State st = state_layout(meta);
    read_planes(*in, path, st);
    if (state_hash(st) != meta.spec.get_string_attribute("inkplay:state_hash"))
        invalid(path, "its planes do not match the hash stored in it (damaged)");
    CheckpointInfo info = checkpoint_info(meta, st.step);
    return {std::move(st), std::move(info)};
}

std::optional<LoadedCheckpoint> load_newest_checkpoint(const std::string& path, std::string& rejected)
{
    for (const std::string& candidate : {path, previous_checkpoint_name(path)}) {
        if (!fs::exists(candidate))
            continue;
        try {
            auto [state, info] = read_checkpoint(candidate);
            return LoadedCheckpoint{candidate, std::move(state), std::move(info)};
        } catch (const Error& e) {
            rejected += std::string(rejected.empty() ? "" : "; ") + e.what();
        }
    }
    return std::nullopt;
}

}  // namespace inkplay::io
