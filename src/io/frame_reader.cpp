#include "io/frame_reader.h"

#include "io/exr_header_check.h"
#include "sim/stamp.h"

#include "common/error.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <vector>

namespace inkplay::io {

using OIIO::Strutil::fmt::format;

namespace {

[[noreturn]] void corrupt(const std::string& path, const std::string& why)
{
    throw Error(ErrorKind::input_corrupt, path + ": " + why);
}

/// Opens the file at the part asked for and checks its header.
std::unique_ptr<OIIO::ImageInput> open_checked(const std::string& path, int part, OIIO::ImageSpec& spec)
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
    auto absurd = [](int w, int h) {
        return w <= 0 || h <= 0 || w > kMaxFrameSide || h > kMaxFrameSide || (long long)w * h > kMaxFramePixels;
    };
    if (absurd(spec.width, spec.height) || absurd(spec.full_width, spec.full_height))
        corrupt(path, format("absurd image size {}x{} (display {}x{}); limit {} per side", spec.width,
                             spec.height, spec.full_width, spec.full_height, kMaxFrameSide));
    if (spec.depth > 1)
        corrupt(path, "volume images are not supported");
    return in;
}

/// All channels as float, placed in the display window (zero outside the data window).
std::vector<float> read_display_window(OIIO::ImageInput& in, const OIIO::ImageSpec& spec, const std::string& path)
{
    const int nch = spec.nchannels;
    std::vector<float> data((size_t)spec.width * spec.height * nch);
    if (!in.read_image(in.current_subimage(), 0, 0, nch, OIIO::TypeFloat, data.data()) || in.has_error()) {
        std::string why = in.geterror();
        corrupt(path, why.empty() ? "truncated or corrupt pixel data" : why);
    }
    if (spec.x == spec.full_x && spec.y == spec.full_y && spec.width == spec.full_width
        && spec.height == spec.full_height)
        return data;
    std::vector<float> full((size_t)spec.full_width * spec.full_height * nch, 0.f);
    for (int y = 0; y < spec.height; ++y) {
        const int fy = spec.y + y - spec.full_y;
        if (fy < 0 || fy >= spec.full_height)
            continue;
        for (int x = 0; x < spec.width; ++x) {
            const int fx = spec.x + x - spec.full_x;
            if (fx < 0 || fx >= spec.full_width)
                continue;
            for (int c = 0; c < nch; ++c)
                full[((size_t)fy * spec.full_width + fx) * nch + c] = data[((size_t)y * spec.width + x) * nch + c];
        }
    }
    return full;
}

int find_channel(const OIIO::ImageSpec& spec, std::initializer_list<std::string> names)
{
    for (const auto& name : names)
        for (int c = 0; c < spec.nchannels; ++c)
            if (spec.channel_name(c) == name)
                return c;
    return -1;
}

sim::Plane extract(const std::vector<float>& data, int nch, int channel, int width, int height)
{
    sim::Plane p(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            p.at(x, y) = data[((size_t)y * width + x) * nch + channel];
    return p;
}

}  // namespace

RawFrame read_frame(const std::string& path, const ReadOptions& options)
{
    OIIO::ImageSpec spec;
    auto in = open_checked(path, options.part, spec);
    const std::string prefix = options.layer.empty() ? "" : options.layer + ".";
    int channel[4] = {
        find_channel(spec, {prefix + "R", prefix + "r", prefix + "red"}),
        find_channel(spec, {prefix + "G", prefix + "g", prefix + "green"}),
        find_channel(spec, {prefix + "B", prefix + "b", prefix + "blue"}),
        find_channel(spec, {prefix + "A", prefix + "a", prefix + "alpha", "A"}),
    };
    if (channel[0] < 0 && options.layer.empty() && spec.nchannels >= 1) {
        // Grey images (Y, or an unnamed first channel) give R = G = B.
        const int grey = find_channel(spec, {"Y", "y"});
        channel[0] = channel[1] = channel[2] = grey >= 0 ? grey : 0;
        if (channel[3] < 0 && spec.alpha_channel >= 0)
            channel[3] = spec.alpha_channel;
    }
    for (int c = 0; c < 3; ++c)
        if (channel[c] < 0)
            corrupt(path, format("has no channel {}{} (channels: {})", prefix, "RGB"[c],
                                 OIIO::Strutil::join(spec.channelnames, ", ")));
    const int water = find_channel(spec, {"water", "water.Y", "water.V"});
    const int glue = find_channel(spec, {"glue", "glue.Y", "glue.V"});

    const std::vector<float> data = read_display_window(*in, spec, path);
    in->close();
    const int w = spec.full_width, h = spec.full_height, nch = spec.nchannels;
    for (size_t i = 0; i < data.size(); ++i)
        if (!std::isfinite(data[i])) {
            const size_t px = i / nch;
            corrupt(path, format("pixel ({}, {}) channel {} is {}", px % w, px / w, spec.channel_name(int(i % nch)),
                                 data[i]));
        }

    RawFrame frame;
    frame.width = w;
    frame.height = h;
    for (int c = 0; c < 3; ++c)
        frame.rgb[c] = extract(data, nch, channel[c], w, h);
    if (channel[3] >= 0)
        frame.alpha = extract(data, nch, channel[3], w, h);
    if (water >= 0)
        frame.water = extract(data, nch, water, w, h);
    if (glue >= 0)
        frame.glue = extract(data, nch, glue, w, h);

    // EXR is always associated; a TIFF says so unless it reports unassociated alpha.
    const bool associated = frame.alpha && spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    if (associated)
        sim::unpremultiply(frame.rgb, *frame.alpha);
    return frame;
}

sim::Plane read_gray(const std::string& path)
{
    OIIO::ImageSpec spec;
    auto in = open_checked(path, 0, spec);
    const std::vector<float> data = read_display_window(*in, spec, path);
    const int w = spec.full_width, h = spec.full_height, nch = spec.nchannels;
    sim::Plane out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float* p = &data[((size_t)y * w + x) * nch];
            out.at(x, y) = nch >= 3 ? 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2] : p[0];
        }
    return out;
}

}  // namespace inkplay::io
