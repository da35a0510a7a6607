#include "io/frame_reader.h"
#include "image/pixels.h"

#include "io/exr_header_check.h"
#include "io/half_pixels.h"
#include "image/pixels.h"

#include "common/error.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace inkplay::io {

using OIIO::Strutil::fmt::format;

namespace {

[[noreturn]] void corrupt(const std::string& path, const std::string& why)
{
    throw Error(ErrorKind::input_corrupt, path + ": " + why);
}

/// Opens the file at the part asked for and checks its header.
std::unique_ptr<OIIO::ImageInput> open_checked(const std::string& path, int part, long long max_pixels,
                                               OIIO::ImageSpec& spec)
{
    if (!OIIO::Filesystem::exists(path))
        throw Error(ErrorKind::input_missing, path + ": no such file");
    if (OIIO::Filesystem::file_size(path) == 0)
        corrupt(path, "empty file (0 bytes)");
    if (const auto problem = exr_header_problem(path))
        corrupt(path, "not a valid EXR file: " + *problem);
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // we unpremultiply ourselves, once
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        std::string why = OIIO::geterror();
        corrupt(path, why.empty() ? "not a readable image" : why);
    }
    if (part > 0 && !in->seek_subimage(part, 0))
        corrupt(path, format("has no part {} (inputPart)", part));
    spec = in->spec();
    if (spec.deep)
        corrupt(path, "deep image data is not supported (flatten it first, e.g. oiiotool --flatten)");
    auto absurd = [&](int w, int h) {
        return w <= 0 || h <= 0 || w > kMaxFrameSide || h > kMaxFrameSide || (long long)w * h > max_pixels;
    };
    if (absurd(spec.width, spec.height) || absurd(spec.full_width, spec.full_height))
        corrupt(path, format("absurd image size {}x{} (display {}x{}); limit {} per side, {} pixels", spec.width,
                             spec.height, spec.full_width, spec.full_height, kMaxFrameSide, max_pixels));
    if (spec.depth > 1)
        corrupt(path, "volume images are not supported");
    if (spec.nchannels > kMaxChannels)
        corrupt(path, format("absurd channel count {}; limit {}", spec.nchannels, kMaxChannels));
    return in;
}

/// Rows read per call: whole line blocks of the common EXR compressions (16 for zip,
/// 32 for piz and dwaa) and few enough that the band stays in cache, so a frame is never
/// held interleaved in memory as a whole. Very wide or many-channel files read fewer
/// rows at a time, so that the band stays under kBandBytes (at least one row or one
/// row of tiles).
constexpr int kBandRows = 64;
constexpr size_t kBandBytes = size_t(32) << 20;
/// Most a band may take when whole rows of tiles make it bigger than kBandBytes: tiles
/// of a real file are far smaller (an 8K-wide row of 256-row tiles, 16 channels, is
/// 128 MB).
constexpr size_t kMaxBandBytes = size_t(256) << 20;

/// Whether no value is NaN or infinite: one branch-free pass that vectorises (the
/// bad value itself is looked for only when there is one).
bool all_finite(const float* values, size_t n)
{
    int bad = 0;
    for (size_t i = 0; i < n; ++i)
        bad |= !(std::fabs(values[i]) <= std::numeric_limits<float>::max());
    return bad == 0;
}

/// Channel `ch` of `count` interleaved pixels of `stride` channels into `out`; the
/// stride as a constant (RGBA, the common case) lets the copy vectorise.
template <int kStride>
void take_channel(const float* pixels, int stride, int ch, float* out, int count)
{
    const int s = kStride > 0 ? kStride : stride;
    for (int x = 0; x < count; ++x)
        out[x] = pixels[size_t(x) * s + ch];
}

/// Reads the data window band by band (all channels, as float) and hands every row that
/// lies in the display window to `take(display_y, display_x, pixels, count)`: `count`
/// interleaved pixels starting at display column `display_x`. Display pixels outside
/// the data window are never handed over; every value handed over is checked finite.
/// `begin()` runs once, after the first band has been read and before any row is handed
/// over (or at once when no part of the data window lies in the display window): a
/// header that promises a huge frame over missing pixel data fails before anything is
/// allocated for the frame.
template <typename Begin, typename TakeRow>
void read_display_rows(OIIO::ImageInput& in, const OIIO::ImageSpec& spec, const std::string& path, Begin&& begin,
                       TakeRow&& take)
{
    const int nch = spec.nchannels;
    const int x0 = std::max(spec.x, spec.full_x), x1 = std::min(spec.x + spec.width, spec.full_x + spec.full_width);
    const int y0 = std::max(spec.y, spec.full_y), y1 = std::min(spec.y + spec.height, spec.full_y + spec.full_height);
    if (x0 >= x1 || y0 >= y1) {
        begin();
        return;
    }
    const size_t row_bytes = size_t(spec.width) * nch * sizeof(float);
    const int rows = int(std::clamp<size_t>(kBandBytes / row_bytes, 1, kBandRows));
    // Tiled files are read in whole rows of tiles, which start at the data window's top.
    const int band_rows = spec.tile_height > 0 ? (rows + spec.tile_height - 1) / spec.tile_height * spec.tile_height
                                               : rows;
    const int first = spec.tile_height > 0 ? spec.y + (y0 - spec.y) / band_rows * band_rows : y0;
    // Half files are read as stored and converted here (exact, vectorised); anything
    // else is converted to float by OIIO.
    bool halves = spec.format == OIIO::TypeDesc::HALF;
    for (const auto& format : spec.channelformats)
        halves = halves && format == OIIO::TypeDesc::HALF;
    const OIIO::TypeDesc type = halves ? OIIO::TypeHalf : OIIO::TypeFloat;
    const size_t band_values = size_t(spec.width) * nch * std::min(band_rows, spec.height);
    if (band_values * sizeof(float) > kMaxBandBytes)
        corrupt(path, format("tiles of {}x{} with {} channels: a row of them is {} MB, more than the {} MB read at "
                             "a time",
                             spec.tile_width, spec.tile_height, nch, band_values * sizeof(float) >> 20,
                             kMaxBandBytes >> 20));
    std::unique_ptr<float[]> band(new float[halves ? size_t(x1 - x0) * nch : band_values]);
    std::unique_ptr<std::uint16_t[]> half_band(halves ? new std::uint16_t[band_values] : nullptr);
    void* const buffer = halves ? static_cast<void*>(half_band.get()) : static_cast<void*>(band.get());
    for (int yb = first; yb < y1; yb += band_rows) {
        const int ye = std::min(yb + band_rows, spec.y + spec.height);
        const int sub = in.current_subimage();
        const bool read = spec.tile_height > 0
                              ? in.read_tiles(sub, 0, spec.x, spec.x + spec.width, yb, ye, spec.z, spec.z + 1, 0, nch,
                                              type, buffer)
                              : in.read_scanlines(sub, 0, yb, ye, spec.z, 0, nch, type, buffer);
        if (!read || in.has_error()) {
            std::string why = in.geterror();
            corrupt(path, why.empty() ? "truncated or corrupt pixel data" : why);
        }
        if (yb == first)
            begin();
        for (int y = std::max(yb, y0); y < std::min(ye, y1); ++y) {
            const size_t offset = (size_t(y - yb) * spec.width + (x0 - spec.x)) * nch;
            const size_t values = size_t(x1 - x0) * nch;
            if (halves)
                halves_to_floats(half_band.get() + offset, band.get(), values);
            const float* row = halves ? band.get() : band.get() + offset;
            if (!all_finite(row, values))
                for (size_t i = 0; i < values; ++i)
                    if (!std::isfinite(row[i]))
                        corrupt(path, format("pixel ({}, {}) channel {} is {}", x0 - spec.full_x + int(i / nch),
                                             y - spec.full_y, spec.channel_name(int(i % nch)), row[i]));
            take(y - spec.full_y, x0 - spec.full_x, row, x1 - x0);
        }
    }
}

/// Display-window planes, zero where the data window does not reach: filled by
/// read_display_rows, so zeroed first only when it will not cover them.
image::Plane display_plane(const OIIO::ImageSpec& spec)
{
    const bool covered = spec.x <= spec.full_x && spec.y <= spec.full_y
                         && spec.x + spec.width >= spec.full_x + spec.full_width
                         && spec.y + spec.height >= spec.full_y + spec.full_height;
    return covered ? image::Plane(spec.full_width, spec.full_height, image::Plane::Uninitialized{})
                   : image::Plane(spec.full_width, spec.full_height);
}

int find_channel(const OIIO::ImageSpec& spec, std::initializer_list<std::string> names)
{
    for (const auto& name : names)
        for (int c = 0; c < spec.nchannels; ++c)
            if (spec.channel_name(c) == name)
                return c;
    return -1;
}

/// The colour layers of a file: each prefix ("ViewLayer.Combined", "diffuse") whose
/// R, G and B channels (or r g b, red green blue) are all there.
std::vector<std::string> colour_layers(const OIIO::ImageSpec& spec)
{
    std::vector<std::string> layers;
    for (int c = 0; c < spec.nchannels; ++c) {
        const std::string name = spec.channel_name(c);
        for (const char* red : {".R", ".r", ".red"}) {
            const std::string suffix(red);
            if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
                continue;
            const std::string layer = name.substr(0, name.size() - suffix.size());
            const char* green = suffix == ".R" ? ".G" : suffix == ".r" ? ".g" : ".green";
            const char* blue = suffix == ".R" ? ".B" : suffix == ".r" ? ".b" : ".blue";
            if (spec.channelindex(layer + green) >= 0 && spec.channelindex(layer + blue) >= 0
                && std::find(layers.begin(), layers.end(), layer) == layers.end())
                layers.push_back(layer);
        }
    }
    return layers;
}

/// The layer to read the colour from when none is asked for: bare R G B; else the one
/// colour layer, or the one named like a renderer's beauty pass (Blender's
/// *.Combined, Nuke's rgba); else "" with `why` saying what there is to choose from.
std::optional<std::string> default_colour_layer(const OIIO::ImageSpec& spec, std::string& why)
{
    if (find_channel(spec, {"R", "r", "red"}) >= 0)
        return std::string();
    const std::vector<std::string> layers = colour_layers(spec);
    if (layers.size() == 1)
        return layers[0];
    std::vector<std::string> beauty;
    for (const auto& layer : layers) {
        const std::string last = OIIO::Strutil::lower(layer.substr(layer.rfind('.') + 1));
        if (last == "combined" || last == "rgba" || last == "beauty")
            beauty.push_back(layer);
    }
    if (beauty.size() == 1)
        return beauty[0];
    why = layers.empty() ? "has no colour channels R, G, B (channels: " + OIIO::Strutil::join(spec.channelnames, ", ") + ")"
                         : "has no bare R, G, B and several colour layers: " + OIIO::Strutil::join(layers, ", ")
                               + " (choose one with inputLayer)";
    return std::nullopt;
}

}  // namespace

namespace {
std::vector<float> chromaticities_in(const OIIO::ImageSpec& spec)
{
    if (const OIIO::ParamValue* c = spec.find_attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8)))
        return {static_cast<const float*>(c->data()), static_cast<const float*>(c->data()) + 8};
    return {};
}
}  // namespace

/// The channels of R, G, B and A (-1: no alpha), from `layer`, or with `layer` empty
/// the file's default colour layer (which it is set to); a file without colour is
/// corrupt, except a grey image (Y, or one or two channels), read as R = G = B.
void find_colour_channels(const OIIO::ImageSpec& spec, const std::string& path, std::string& layer, int channel[4])
{
    bool grey_image = false;
    if (layer.empty()) {
        std::string why;
        if (const auto found = default_colour_layer(spec, why)) {
            layer = *found;
        } else {
            // A grey image (Y, or one or two channels: Y and alpha) gives R = G = B; any
            // other file without colour is refused, never read as grey by accident.
            grey_image = find_channel(spec, {"Y", "y"}) >= 0 || spec.nchannels <= 2;
            if (!grey_image)
                corrupt(path, why);
        }
    }
    const std::string prefix = layer.empty() ? "" : layer + ".";
    const int found[4] = {
        find_channel(spec, {prefix + "R", prefix + "r", prefix + "red"}),
        find_channel(spec, {prefix + "G", prefix + "g", prefix + "green"}),
        find_channel(spec, {prefix + "B", prefix + "b", prefix + "blue"}),
        find_channel(spec, {prefix + "A", prefix + "a", prefix + "alpha", "A"}),
    };
    std::copy(found, found + 4, channel);
    if (grey_image) {
        const int grey = find_channel(spec, {"Y", "y"});
        channel[0] = channel[1] = channel[2] = grey >= 0 ? grey : 0;
        if (channel[3] < 0 && spec.alpha_channel >= 0)
            channel[3] = spec.alpha_channel;
    }
    for (int c = 0; c < 3; ++c)
        if (channel[c] < 0) {
            const std::vector<std::string> layers = colour_layers(spec);
            corrupt(path, format("has no channel {}{} ({}: {})", prefix, "RGB"[c],
                                 layers.empty() ? "channels" : "its colour layers",
                                 OIIO::Strutil::join(layers.empty() ? spec.channelnames : layers, ", ")));
        }
}

namespace {
/// The string attributes a Cryptomatte writes (cryptomatte/<key>/name ...).
std::vector<std::pair<std::string, std::string>> cryptomatte_attributes(const OIIO::ImageSpec& spec)
{
    std::vector<std::pair<std::string, std::string>> out;
    for (const OIIO::ParamValue& p : spec.extra_attribs)
        if (OIIO::Strutil::starts_with(p.name().string(), "cryptomatte/") && p.type() == OIIO::TypeString)
            out.emplace_back(p.name().string(), p.get_string());
    return out;
}
}  // namespace

FrameHeader read_header(const std::string& path, const ReadOptions& options)
{
    OIIO::ImageSpec spec;
    auto in = open_checked(path, options.part, options.max_pixels, spec);
    std::string why;
    const std::string layer = options.layer.empty() ? default_colour_layer(spec, why).value_or("") : options.layer;
    return {spec.full_width, spec.full_height, chromaticities_in(spec), layer, spec.channelnames,
            cryptomatte_attributes(spec)};
}

RawFrame read_frame(const std::string& path, const ReadOptions& options)
{
    OIIO::ImageSpec spec;
    auto in = open_checked(path, options.part, options.max_pixels, spec);
    if (options.width > 0 && (spec.full_width != options.width || spec.full_height != options.height))
        throw Error(ErrorKind::input_corrupt,
                    format("{}: frame is {}x{} but the sequence is {}x{} (set by its first frame); resize the "
                           "sequence to one size",
                           path, spec.full_width, spec.full_height, options.width, options.height));
    std::string layer = options.layer;
    int channel[4] = {-1, -1, -1, -1};
    if (!options.extra_only)
        find_colour_channels(spec, path, layer, channel);
    const int water = options.extra_only ? -1 : find_channel(spec, {"water", "water.Y", "water.V"});
    const int glue = options.extra_only ? -1 : find_channel(spec, {"glue", "glue.Y", "glue.V"});
    std::vector<int> extra;
    for (const std::string& name : options.extra_channels) {
        extra.push_back(spec.channelindex(name));
        if (extra.back() < 0)
            corrupt(path, "has no channel " + name);
    }

    RawFrame frame;
    frame.width = spec.full_width;
    frame.height = spec.full_height;
    frame.layer = layer;
    frame.chromaticities = chromaticities_in(spec);
    frame.cryptomatte = cryptomatte_attributes(spec);
    // Each plane and the channel it takes: R G B, then alpha, water, glue when present.
    std::vector<std::pair<image::Plane*, int>> wanted;
    frame.extra.resize(extra.size());
    auto allocate_planes = [&] {
        for (int c = 0; c < 3 && !options.extra_only; ++c) {
            frame.rgb[c] = display_plane(spec);
            wanted.push_back({&frame.rgb[c], channel[c]});
        }
        for (auto [plane, ch] : {std::pair{&frame.alpha, channel[3]}, {&frame.water, water}, {&frame.glue, glue}})
            if (ch >= 0) {
                *plane = display_plane(spec);
                wanted.push_back({&**plane, ch});
            }
        for (size_t i = 0; i < extra.size(); ++i) {
            frame.extra[i] = display_plane(spec);
            wanted.push_back({&frame.extra[i], extra[i]});
        }
    };
    const int nch = spec.nchannels;
    read_display_rows(*in, spec, path, allocate_planes, [&](int y, int x0, const float* px, int count) {
        for (auto [plane, ch] : wanted) {
            float* out = plane->row(y) + x0;
            if (nch == 4)
                take_channel<4>(px, nch, ch, out, count);
            else
                take_channel<0>(px, nch, ch, out, count);
        }
    });
    in->close();

    // EXR is always associated; a TIFF says so unless it reports unassociated alpha.
    const bool associated = frame.alpha && spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    if (associated)
        image::unpremultiply(frame.rgb, *frame.alpha);
    return frame;
}

image::Plane read_gray(const std::string& path)
{
    OIIO::ImageSpec spec;
    auto in = open_checked(path, 0, kMaxFramePixels, spec);
    image::Plane out;
    const int nch = spec.nchannels;
    read_display_rows(*in, spec, path, [&] { out = display_plane(spec); }, [&](int y, int x0, const float* px, int count) {
        float* row = out.row(y) + x0;
        for (int x = 0; x < count; ++x) {
            const float* p = px + size_t(x) * nch;
            row[x] = nch >= 3 ? 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2] : p[0];
        }
    });
    return out;
}

}  // namespace inkplay::io
