#pragma once
/// \file shot.h
/// One shot simulated frame by frame: its parameters, its paper, the simulation, and
/// where it is in the shot. The CLI's frame loop (frame_loop.cpp), the Python module
/// and the frei0r filter each drive one, so that a frame deposits, steps, renders and
/// checkpoints the same way in all three.

#include "config/param_set.h"
#include "io/checkpoint.h"
#include "sim/follow/carry.h"
#include "sim/render.h"
#include "sim/simulation.h"
#include "sim/stamp.h"
#include "sim/frame_pixels.h"

#include <optional>
#include <string>
#include <vector>

namespace inkplay::app {

class Shot {
public:
    struct Setup {
        /// Where the alum and pinning textures a config names are saved and reused, the
        /// output folder for the CLI ("" with `save_textures` false: nothing is read or
        /// written for them).
        std::string paper_dir;
        bool save_textures = false;
        bool strict = false;   ///< a farm run: a missing grain texture is an error, not blank paper
        std::string input_id;  ///< which input the shot is made from: its checkpoints record it
    };

    /// Where the shot is: the number of the frame it continues with, the steps of that
    /// frame already run (0: not deposited yet), the last output frame written. Whoever
    /// drives the shot numbers its frames; a checkpoint keeps the position.
    struct Position {
        int next_frame = 0;
        int steps_done = 0;
        std::optional<int> last_written;
    };

    /// A new shot of width x height with `params` (validated), on the paper they describe.
    Shot(config::ParamSet params, int width, int height, const Setup& setup);
    /// Continues a checkpoint. Refused (Error(config), naming what differs) when it was
    /// made with other parameters or from another input than `input_id` (empty: any),
    /// or, with width > 0, for another canvas size.
    Shot(config::ParamSet params, io::LoadedCheckpoint checkpoint, const std::string& input_id, int width = 0,
         int height = 0);

    /// Deposits a frame by the thesis' alpha rules and amounts (stamp.h), pixels in the
    /// working space; in temporal follow only where the carried paper lacks it
    /// (sim::follow_deposit). Papers per object are blended in first (sim::blend_papers).
    /// A frame of another size is an Error(usage).
    void deposit(const sim::FramePixels& pixels);
    /// The per-site parameters of `pixels` (art direction) for the next steps, without
    /// depositing it (a resumed shot's: FrameLoop).
    void direct(const sim::FramePixels& pixels) { m_simulation.direct(pixels.site); }
    /// Temporal follow, before frame `number`'s deposit: carries the paper and its ink
    /// from the frame before by both frames' motion vectors (`pixels.motion`, then kept
    /// for the next frame; by this frame's alone when the frame before had none, and the
    /// message returned says so). Nothing in accumulate, for a frame without vectors, or
    /// on a new shot's first frame.
    std::optional<std::string> carry_to(int number, sim::FramePixels& pixels);
    /// A resumed shot: the vectors of frame `number`, the one before the shot's next
    /// (read again from the input), for that next frame's carry.
    void recall_vectors(int number, sim::FrameVectors vectors);
    bool follows() const { return m_follow; }
    /// `steps` steps (stepsPerFrame when < 0).
    void step(int steps = -1);
    /// The ink as a layer in the working space: straight colour and alpha, which over
    /// white give the rendered paper (image::separate_ink_layer).
    sim::Rendered render() const;

    const Position& position() const { return m_position; }
    void set_position(const Position& position) { m_position = position; }
    /// The whole state, the position, the parameters and the input, atomically (the
    /// previous checkpoint kept beside it).
    void save_checkpoint(const std::string& path) const;

    int width() const { return m_simulation.state().width(); }
    int height() const { return m_simulation.state().height(); }
    const config::ParamSet& params() const { return m_params; }
    const sim::Simulation& simulation() const { return m_simulation; }
    const std::string& input_id() const { return m_input_id; }
    /// What setting up the paper said (a missing grain texture ...) and did, for the
    /// host to show; "" / empty for a resumed shot, whose paper is in its state.
    const std::vector<std::string>& warnings() const { return m_warnings; }
    const std::vector<std::string>& notes() const { return m_notes; }
    const std::string& paper_description() const { return m_paper; }

private:
    config::ParamSet m_params;
    sim::StampRules m_rules;
    bool m_follow = false;
    sim::CarryRules m_carry_rules;
    float m_disocclusion_tolerance = 0;
    bool m_resumed = false;  ///< made from a checkpoint: its next frame carries from the one before
    std::optional<sim::FrameVectors> m_vectors;  ///< temporal follow: the last frame's motion vectors...
    std::optional<int> m_vectors_number;         ///< ...and its number
    float m_refresh_rate = 0;
    std::string m_input_id;
    std::vector<std::string> m_warnings, m_notes;
    std::string m_paper;
    Position m_position;
    sim::Simulation m_simulation;
    std::vector<sim::PaperTextures> m_object_papers;  ///< art::Direction::papers()'s, generated
};

}  // namespace inkplay::app
