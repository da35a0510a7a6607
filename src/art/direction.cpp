#include "art/direction.h"

#include "common/error.h"
#include "common/numbers.h"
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
    for (const Override& o : overrides)
        out.push_back(o.object ? format("{} = {} inside the objects '{}' of the Cryptomatte {}", o.param,
                                        format_number(o.value), o.name, cryptomatte)
                               : format("{} = {} inside the matte {} of the input frames", o.param,
                                        format_number(o.value), o.name));
    return out;
}

Direction direction_of(const config::ParamSet& params)
{
    Direction d;
    d.cryptomatte = params.text("cryptomatte");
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
                d.overrides.push_back({def->name, object, values[i], number(values[i + 1])});
        }
    }
    return d;
}

std::map<std::string, image::Plane> resolve(const Direction& direction, const config::ParamSet& params,
                                            const FrameMattes& frame, int width, int height)
{
    std::map<std::string, image::Plane> out;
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
    for (const Override& o : direction.overrides) {
        image::Plane object;  // (a matte channel is read where it is, not copied)
        if (o.object)
            object = matte(frame.ranks, ids_for(*frame.cryptomatte, o.name, nullptr));
        const image::Plane& coverage = o.object ? object : frame.channels.at({"", o.name});
        image::Plane& v = out[o.param];
        image::parallel_for_index(size_t(height), [&](size_t yi) {
            const int y = int(yi);
            for (int x = 0; x < width; ++x) {
                const float c = coverage.at(x, y);
                v.at(x, y) = std::lerp(v.at(x, y), o.value, std::isnan(c) ? 0.f : std::clamp(c, 0.f, 1.f));
            }
        });
    }
    return out;
}

void give(std::map<std::string, image::Plane> values, sim::FramePixels& pixels)
{
    for (auto& [name, plane] : values) {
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
