#include "motion/convention.h"

#include "common/error.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <set>

namespace inkplay::motion {

namespace Strutil = OIIO::Strutil;

std::optional<Convention> convention_of(const config::ParamSet& params, const std::string& prefix)
{
    Convention c;
    c.prefix = prefix;
    c.preset = params.text(prefix + "Vectors");
    if (c.preset == "none")
        return std::nullopt;
    c.sequence = params.path(prefix + "Sequence");
    c.layer = params.text(prefix + "Layer");
    c.x = params.text(prefix + "X");
    c.y = params.text(prefix + "Y");
    if (prefix == "motion") {
        c.reverse_x = params.text(prefix + "ReverseX");
        c.reverse_y = params.text(prefix + "ReverseY");
    }
    c.forward = params.text(prefix + "Direction") == "forward";
    c.y_up = params.text(prefix + "YAxis") == "up";
    c.scale = float(params.real(prefix + "Scale"));
    c.premultiplied = params.boolean(prefix + "Premultiplied");
    if (c.x.empty() || c.y.empty())
        throw Error(ErrorKind::config, params.origin(prefix + "Vectors") + ": " + prefix + "Vectors: " + c.preset +
                                           " needs the channels: set " + prefix + "X and " + prefix + "Y (and " +
                                           prefix + "Layer, " + prefix + "Direction, " + prefix + "YAxis)");
    return c;
}

namespace {

/// "-Z" -> ("Z", true).
std::pair<std::string, bool> signed_name(const std::string& name)
{
    if (!name.empty() && name[0] == '-')
        return {name.substr(1), true};
    return {name, false};
}

std::string layer_of(const std::string& channel)
{
    const size_t dot = channel.rfind('.');
    return dot == std::string::npos ? "" : channel.substr(0, dot);
}

bool has(const std::vector<std::string>& names, const std::string& name)
{
    return std::find(names.begin(), names.end(), name) != names.end();
}

std::string layers_of(const std::vector<std::string>& names)
{
    std::set<std::string> layers;
    for (const auto& n : names)
        layers.insert(layer_of(n).empty() ? n : layer_of(n));
    return Strutil::join(std::vector<std::string>(layers.begin(), layers.end()), ", ");
}

/// The layer a convention names in these channels: itself, or for "*.Vector" the one
/// layer that ends so and holds the x channel.
std::string find_layer(const Convention& c, const std::vector<std::string>& names, const std::string& file)
{
    if (!Strutil::starts_with(c.layer, "*."))
        return c.layer;
    const std::string ending = c.layer.substr(1), bare = c.layer.substr(2); // ".Vector", "Vector"
    const std::string x = signed_name(c.x).first;
    std::set<std::string> found;
    for (const auto& n : names) {
        const std::string layer = layer_of(n);
        if (n == layer + "." + x && (layer == bare || Strutil::ends_with(layer, ending)))
            found.insert(layer);
    }
    if (found.size() == 1)
        return *found.begin();
    throw Error(ErrorKind::input_corrupt,
                file + ": " + c.prefix + "Layer " + c.layer + ": " +
                    (found.empty()
                         ? "no layer of that name with a channel " + x
                         : "several layers match (" +
                               Strutil::join(std::vector<std::string>(found.begin(), found.end()), ", ") + ")") +
                    "; name it with " + c.prefix + "Layer (the file's layers: " + layers_of(names) + ")");
}

} // namespace

Channels find_channels(const Convention& c, const std::vector<std::string>& names, const std::string& file)
{
    const std::string layer = find_layer(c, names, file);
    // A channel is looked for in the layer, unless it already names a layer of its own
    // and the layer holds no channel of that name: a preset's `backward.u` with
    // motionLayer `backward` is backward.u, not backward.backward.u.
    auto full = [&](const std::string& name) {
        if (layer.empty())
            return name;
        const std::string in_layer = layer + "." + name;
        return has(names, in_layer) || name.find('.') == std::string::npos ? in_layer : name;
    };
    Channels out;
    std::tie(out.x, out.negate_x) = signed_name(c.x);
    std::tie(out.y, out.negate_y) = signed_name(c.y);
    out.x = full(out.x);
    out.y = full(out.y);
    for (const std::string& name : {out.x, out.y})
        if (!has(names, name))
            throw Error(ErrorKind::input_corrupt, file + ": has no channel " + name + " for " + c.prefix + "Vectors " +
                                                      c.preset + " (the file's layers: " + layers_of(names) + ")");
    if (!c.reverse_x.empty() && !c.reverse_y.empty()) {
        auto [rx, nx] = signed_name(c.reverse_x);
        auto [ry, ny] = signed_name(c.reverse_y);
        if (has(names, full(rx)) && has(names, full(ry))) {
            out.reverse = {full(rx), full(ry)};
            out.negate_reverse_x = nx;
            out.negate_reverse_y = ny;
        }
    }
    return out;
}

std::string describe(const Convention& c, const Channels& ch)
{
    auto name = [](const std::string& n, bool negated) { return (negated ? "-" : "") + n; };
    std::string out = name(ch.x, ch.negate_x) + ", " + name(ch.y, ch.negate_y);
    if (ch.reverse)
        out += " (the other way " + name(ch.reverse->first, ch.negate_reverse_x) + ", " +
               name(ch.reverse->second, ch.negate_reverse_y) + ")";
    out += " (" + c.prefix + "Vectors " + c.preset + ": to the " + (c.forward ? "next" : "previous") + " frame, y " +
           (c.y_up ? "up" : "down");
    if (c.scale != 1.f)
        out += Strutil::fmt::format(", x {:g}", c.scale);
    if (c.premultiplied)
        out += ", premultiplied";
    if (!c.sequence.empty())
        out += ", from " + c.sequence;
    return out + ")";
}

} // namespace inkplay::motion
