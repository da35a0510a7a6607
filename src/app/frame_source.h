#pragma once
/// \file frame_source.h
/// Input frames as the model takes them: read (io/), converted into the working space
/// (color/), with their motion vectors and velocity layer decoded (motion/) when the
/// parameters ask for them.

#include "art/direction.h"
#include "color/color_pipeline.h"
#include "config/param_set.h"
#include "io/frame_reader.h"
#include "io/sequence.h"
#include "motion/convention.h"
#include "sim/frame_pixels.h"

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace inkplay::app {

class FrameSource {
public:
    /// A motionSequence or velocitySequence that names no file is an Error(input_missing).
    FrameSource(const config::ParamSet& params, const color::ColorPipeline& colour);

    /// Reads `path`, the shot's frame `number` (the number a motionSequence's or
    /// velocitySequence's frame has too); with width/height > 0, a frame of another
    /// size is an Error(input_corrupt) naming both sizes (0, 0: any size).
    sim::FramePixels read(const std::string& path, int number, int width, int height) const;
    /// Frame `number`'s motion vectors alone (what a resumed shot needs of the frame
    /// before it), from `path` or the motion sequence.
    sim::FrameVectors read_motion(const std::string& path, int number, int width, int height) const;
    bool reads_motion() const { return bool(m_motion); }
    /// Art direction gives some parameters per site (art/direction.h).
    bool directs() const { return !m_direction.empty(); }

    /// The colour space a frame is read in and why (its header's chromaticities, the
    /// config's rules, OpenEXR's convention), and the layer its colour comes from, for
    /// the start-up report.
    struct InputDescription {
        std::string space, why, layer;
        std::vector<std::string> vectors;  ///< "motion: ..." and "velocity: ..." lines
        std::vector<std::string> direction;  ///< what art direction reads and sets, one line each
        std::vector<std::string> warnings;   ///< object names that select nothing
    };
    InputDescription describe_input(const std::string& path, int number) const;

private:
    std::shared_ptr<const sim::Palette> m_palette;
    mutable std::optional<std::vector<std::string>> m_pigment_channels;
    /// Vectors of one kind (motion or velocity): their convention, the sequence they are
    /// in (or the input frames), their channels (found in the first file read).
    struct Vectors {
        motion::Convention convention;
        std::optional<io::InputSpec> sequence;
        mutable std::optional<motion::Channels> channels;
        std::vector<std::string> names(const std::string& file) const;
        std::string file_for(const std::string& input, int number) const;
    };
    /// Per palette pigment, its `pigment.<name>` channel in the frames ("" for none),
    /// found in the first file read; empty when the frames carry none (the colour is
    /// fitted). A `pigment.*` channel of no palette pigment is an Error naming it.
    const std::vector<std::string>& pigment_channels(const std::string& file) const;
    sim::FrameVectors read_vectors(const Vectors& v, const std::string& input, int number, int width, int height,
                                   io::RawFrame* raw, size_t first) const;

    /// Art direction's channels of the input frames (full names, found in the first
    /// file) and its Cryptomatte's rank channels, appended to a read's extra channels.
    std::vector<std::string> direction_names(const std::string& file) const;
    /// The frame's directed parameters (art/direction.h) into `pixels`, from the extra
    /// channels of `raw` from `first` on and the sequences' frames `number`.
    void direct(const std::string& path, io::RawFrame& raw, size_t first, int number,
                sim::FramePixels& pixels) const;

    const color::ColorPipeline& m_colour;
    config::ParamSet m_params;  ///< the shot values art direction starts from
    art::Direction m_direction;
    std::map<std::string, io::InputSpec> m_direction_sequences;  ///< by pattern
    mutable std::optional<std::vector<std::string>> m_direction_channels, m_rank_channels;
    io::ReadOptions m_read;
    std::string m_input_space;  ///< "" = the config's file rules
    std::optional<Vectors> m_motion, m_velocity;
    int m_steps_per_frame = 1;
    float m_motion_margin = 0;
    mutable std::mutex m_channels_mutex;  ///< (the read-ahead thread finds them too)
};

}  // namespace inkplay::app
