#pragma once
/// \file frame_sink.h
/// The state to output files: render (sim/), convert to the output space (color/),
/// premultiply for EXR, add AOV layers, write atomically (io/).

#include "color/color_pipeline.h"
#include "config/param_set.h"
#include "io/frame_writer.h"
#include "sim/params.h"
#include "sim/state.h"

#include <string>
#include <vector>

namespace inkplay::app {

class FrameSink {
public:
    /// Validates compression, pixel type and AOV names for `pattern` up front.
    FrameSink(const config::ParamSet& params, const color::ColorPipeline& colour, std::string pattern,
              std::vector<std::string> aovs);

    std::string name_for(int output_number) const;
    /// Writes frame `output_number`; returns the file name.
    std::string write(const sim::State& state, const sim::InkParams& params, int output_number) const;
    const std::string& output_space() const { return m_output_space; }
    /// Channels per written pixel (RGBA and the AOV layers).
    int channel_count() const;
    /// Bytes per channel of the file's pixel type.
    int bytes_per_channel() const;

private:
    const color::ColorPipeline& m_colour;
    std::string m_pattern;
    std::vector<std::string> m_aovs;
    std::string m_output_space;
    io::WriteOptions m_options;
    bool m_premultiply = false;
};

}  // namespace inkplay::app
