#pragma once
/// \file frame_reader.h
/// Reads one input frame (EXR or TIFF, any layout OIIO reads) into float planes at
/// display-window size, with unpremultiplied colour.

#include "image/plane.h"

#include <array>
#include <optional>
#include <vector>
#include <string>

namespace inkplay::io {

/// Largest frame accepted, per side and in total, and most channels: a header beyond
/// these is corrupt or hostile, and allocating for it would take the machine down.
constexpr int kMaxFrameSide = 32768;
constexpr long long kMaxFramePixels = 1ll << 28;
constexpr int kMaxChannels = 1024;

struct ReadOptions {
    /// EXR layer holding the colour ("diffuse" -> diffuse.R ...); "": bare R G B, else
    /// the file's one colour layer or its beauty pass (Blender's ViewLayer.Combined,
    /// Nuke's rgba), else the read is refused listing the layers to choose from.
    std::string layer;
    int part = 0;       ///< EXR part (OIIO subimage)
    /// The display window every frame of the sequence has (0 = any): a frame of another
    /// size is rejected from its header, before any pixel is decoded.
    int width = 0, height = 0;
    /// Largest data or display window accepted, in pixels (the fuzzer asks for less, so
    /// that each input decodes in well under its time limit).
    long long max_pixels = kMaxFramePixels;
    /// More channels to read, by their full names (motion vectors: "ViewLayer.Vector.X"),
    /// into RawFrame::extra in this order; a frame without one is corrupt.
    std::vector<std::string> extra_channels;
    /// Read only the extra channels (a separate sequence of vectors: no colour needed).
    bool extra_only = false;
};

struct RawFrame {
    int width = 0, height = 0;   ///< the display window
    std::string layer;           ///< the layer the colour came from ("" = bare R G B)
    std::vector<float> chromaticities;  ///< the file's (8 floats), when it has them
    std::array<image::Plane, 3> rgb;  ///< unpremultiplied, in the file's colour space
    std::optional<image::Plane> alpha;
    std::optional<image::Plane> water;  ///< a `water` channel, when the file has one
    std::optional<image::Plane> glue;   ///< a `glue` channel, when the file has one
    std::vector<image::Plane> extra;    ///< ReadOptions::extra_channels, as stored (never unpremultiplied)
    std::vector<std::pair<std::string, std::string>> cryptomatte;  ///< the header's cryptomatte/... attributes
};

/// Throws Error(input_missing) or Error(input_corrupt), naming the file and the cause.
RawFrame read_frame(const std::string& path, const ReadOptions& options = {});

/// What a frame's header says without decoding a pixel.
struct FrameHeader {
    int width = 0, height = 0;          ///< the display window
    std::vector<float> chromaticities;  ///< (8 floats) when the file has them
    std::string layer;                  ///< the layer read_frame takes the colour from ("" = bare R G B)
    std::vector<std::string> channels;  ///< every channel's name
    std::vector<std::pair<std::string, std::string>> cryptomatte;  ///< the cryptomatte/... attributes
};
FrameHeader read_header(const std::string& path, const ReadOptions& options = {});

/// Reads the first channel (or the luminance of RGB) of an image, e.g. a texture.
image::Plane read_gray(const std::string& path);

}  // namespace inkplay::io
