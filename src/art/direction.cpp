#include "art/direction.h"

#include "common/error.h"
#include "common/numbers.h"
#include "config/presets.h"
#include "image/parallel.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>

namespace inkplay::art {

using OIIO::Strutil::fmt::format;

namespace {

float number(const std::string& s) { return float(parse_number(s).value_or(0.0)); }

std::string format_number(float v) { return format("{:g}", v); }

/// "ctrl.R" or "ctrl.#.exr:R".
ChannelRef channel_ref(const std::string& source)
{
    const size_t colon = source.rfind(':');
    if (colon == std::string::npos)
        return {"", source};
    return {source.substr(0, colon), source.substr(colon + 1)};
}

std::string shown(const ChannelRef& c)
{
    return c.sequence.empty() ? "channel " + c.channel + " of the input frames"
                              : "channel " + c.channel + " of " + c.sequence;
}

}  // namespace

bool Direction::uses_cryptomatte() const
{
    return std::any_of(overrides.begin(), overrides.end(), [](const Override& o) { return o.object; });
}

std::vector<std::string> Direction::params() const
{
    std::vector<std::string> out;
    for (const config::ParamDef* def : config::mappable_params()) {
        const bool mapped = std::any_of(maps.begin(), maps.end(), [&](const ParamMap& m) { return m.param == def->name; });
        const bool overridden =
            std::any_of(overrides.begin(), overrides.end(), [&](const Override& o) { return o.param == def->name; });
        if (mapped || overridden)
            out.push_back(def->name);
    }
    return out;
}

std::vector<std::string> Direction::papers() const
{
    std::vector<std::string> out;
    for (const Override& o : overrides)
        if (o.param == "paper" && std::find(out.begin(), out.end(), o.paper) == out.end())
            out.push_back(o.paper);
    return out;
}

std::vector<ChannelRef> Direction::channels() const
{
    std::vector<ChannelRef> out;
    auto add = [&](const ChannelRef& c) {
        if (std::find_if(out.begin(), out.end(), [&](const ChannelRef& o) { return !(o < c) && !(c < o); }) == out.end())
            out.push_back(c);
    };
    for (const ParamMap& m : maps)
        add(m.source);
    for (const Override& o : overrides)
        if (!o.object)
            add({"", o.name});
    std::stable_partition(out.begin(), out.end(), [](const ChannelRef& c) { return c.sequence.empty(); });
    return out;
}

std::vector<std::string> Direction::describe() const
{
    std::vector<std::string> out;
    for (const ParamMap& m : maps)
        out.push_back(format("{} from {}: {} at {} .. {} at {}", m.param, shown(m.source), format_number(m.lo),
                             format_number(m.from), format_number(m.hi), format_number(m.to)));
    for (const Override& o : overrides) {
        const std::string value = o.param == "paper" ? o.paper : format_number(o.value);
        out.push_back((o.object ? format("{} = {} inside the objects '{}' of the Cryptomatte {}", o.param, value,
                                         o.name, cryptomatte)
                                : format("{} = {} inside the matte {} of the input frames", o.param, value, o.name))
                      + o.note);
    }
    return out;
}

Direction direction_of(const config::ParamSet& params)
{
    Direction d;
    d.cryptomatte = params.text("cryptomatte");
    for (const bool object : {true, false}) {  // papers, and the per-site parameters they bring
        const auto& values = params.values(object ? "object paper" : "matte paper");
        for (size_t i = 0; i + 1 < values.size(); i += 2) {
            const std::string paper = config::normalize_key(values[i + 1]);  // (choices are lower case)
            const config::ParamSet on_paper = config::with_paper(params, paper);
            std::vector<std::string> whole;  // what the paper sets that the model takes for the whole frame
            const std::string& recipe = config::find_param("paper")->group;  // (the textures': generated)
            for (const config::ParamDef& def : config::param_table())
                if (!def.mappable && def.type == config::ParamType::real && def.group != recipe
                    && on_paper.real(def.name) != params.real(def.name))
                    whole.push_back(format("{} {}", def.name, on_paper.written(def.name)));
            d.overrides.push_back({"paper", object, values[i], 0, paper,
                                   whole.empty() ? "" : format(" (not per site: its {}; the shot's value holds)",
                                                               OIIO::Strutil::join(whole, ", "))});
            for (const config::ParamDef* def : config::mappable_params())
                if (on_paper.real(def->name) != params.real(def->name))
                    d.overrides.push_back({def->name, object, values[i], float(on_paper.real(def->name)), "",
                                           format(" (paper {}'s)", paper)});
        }
    }
    for (const config::ParamDef* def : config::mappable_params()) {
        const auto& map = params.values("map " + def->name);
        if (!map.empty()) {
            ParamMap m{def->name, channel_ref(map[0]), number(map[1]), number(map[2])};
            if (map.size() == 5)
                m.from = number(map[3]), m.to = number(map[4]);
            d.maps.push_back(m);
        }
        for (const bool object : {true, false}) {
            const auto& values = params.values((object ? "object " : "matte ") + def->name);
            for (size_t i = 0; i + 1 < values.size(); i += 2)
                d.overrides.push_back({def->name, object, values[i], number(values[i + 1]), "", ""});
        }
    }
    return d;
}

Resolved resolve(const Direction& direction, const config::ParamSet& params, const FrameMattes& frame, int width,
                 int height)
{
    Resolved resolved;
    std::map<std::string, image::Plane>& out = resolved.values;
    for (const std::string& name : direction.params()) {
        image::Plane& v = out[name];
        v = image::Plane(width, height, image::Plane::Uninitialized{});
        v.fill(float(params.real(name)));
    }
    for (const ParamMap& m : direction.maps) {
        const image::Plane& c = frame.channels.at(m.source);
        image::Plane& v = out[m.param];
        const float scale = 1.f / (m.to - m.from);
        image::parallel_for_index(size_t(height), [&](size_t yi) {
            const int y = int(yi);
            for (int x = 0; x < width; ++x) {
                // (from 0 to 1: t is the channel's value itself, bit for bit)
                const float t = m.from == 0.f && m.to == 1.f ? c.at(x, y) : (c.at(x, y) - m.from) * scale;
                v.at(x, y) = std::lerp(m.lo, m.hi, std::isnan(t) ? 0.f : std::clamp(t, 0.f, 1.f));
            }
        });
    }
    const std::vector<std::string> papers = direction.papers();
    for (const Override& o : direction.overrides) {
        image::Plane object;  // (a matte channel is read where it is, not copied)
        if (o.object)
            object = matte(frame.ranks, ids_for(*frame.cryptomatte, o.name, nullptr));
        const image::Plane& coverage = o.object ? object : frame.channels.at({"", o.name});
        if (o.param == "paper") {
            sim::PaperLayer layer{int(std::find(papers.begin(), papers.end(), o.paper) - papers.begin()),
                                  image::Plane(width, height, image::Plane::Uninitialized{})};
            image::parallel_for_index(size_t(height), [&](size_t yi) {
                const int y = int(yi);
                for (int x = 0; x < width; ++x) {
                    const float c = coverage.at(x, y);
                    layer.coverage.at(x, y) = std::isnan(c) ? 0.f : std::clamp(c, 0.f, 1.f);
                }
            });
            resolved.papers.push_back(std::move(layer));
            continue;
        }
        image::Plane& v = out[o.param];
        image::parallel_for_index(size_t(height), [&](size_t yi) {
            const int y = int(yi);
            for (int x = 0; x < width; ++x) {
                const float c = coverage.at(x, y);
                v.at(x, y) = std::lerp(v.at(x, y), o.value, std::isnan(c) ? 0.f : std::clamp(c, 0.f, 1.f));
            }
        });
    }
    return resolved;
}

void give(Resolved resolved, sim::FramePixels& pixels)
{
    pixels.papers = std::move(resolved.papers);
    for (auto& [name, plane] : resolved.values) {
        std::optional<image::Plane>* slot = name == "waterAmount" ? &pixels.water_amount
                                            : name == "glueAmount" ? &pixels.glue_amount
                                                                   : nullptr;
        for (const sim::SiteParam& s : sim::site_params())
            if (!slot && name == s.name)
                slot = &s.plane(pixels.site);
        if (!slot)
            throw Error(ErrorKind::usage,
                        format("'{}' takes no value per site; those that do: {}", name, config::mappable_names()));
        *slot = std::move(plane);
    }
}

std::string find_channel(const std::string& wanted, const std::vector<std::string>& channels, const std::string& file)
{
    if (std::find(channels.begin(), channels.end(), wanted) != channels.end())
        return wanted;
    std::vector<std::string> ending;
    for (const std::string& c : channels)
        if (OIIO::Strutil::ends_with(c, "." + wanted))
            ending.push_back(c);
    if (ending.size() == 1)
        return ending[0];
    if (ending.empty())
        throw Error(ErrorKind::input_corrupt, format("{}: no channel '{}' (art direction); the file has {}", file,
                                                     wanted, OIIO::Strutil::join(channels, ", ")));
    throw Error(ErrorKind::input_corrupt, format("{}: '{}' could be any of {}: name it in full", file, wanted,
                                                 OIIO::Strutil::join(ending, ", ")));
}

std::vector<std::string> unmatched_objects(const Direction& direction, const CryptomatteHeader& header)
{
    std::vector<std::string> out;
    for (const Override& o : direction.overrides) {
        bool matched = false;
        if (o.object) {
            ids_for(header, o.name, &matched);
            if (!matched && std::find(out.begin(), out.end(), o.name) == out.end())
                out.push_back(o.name);
        }
    }
    return out;
}

}  // namespace inkplay::art
