#include "app/shot.h"

#include "app/ink_params.h"
#include "app/paper_setup.h"
#include "app/shot_checkpoint.h"
#include "art/direction.h"
#include "common/error.h"
#include "image/pixels.h"
#include "motion/vectors.h"
#include "sim/follow/lag.h"

#include <OpenImageIO/strutil.h>

#include <utility>

namespace inkplay::app {

using OIIO::Strutil::fmt::format;

namespace {
sim::CarryRules carry_rules(const config::ParamSet& params)
{
    sim::CarryRules rules;
    const std::string follow = params.text("paperFollow");
    rules.paper = follow == "camera" ? sim::PaperFollow::camera
                  : follow == "screen" ? sim::PaperFollow::screen
                                       : sim::PaperFollow::content;
    rules.stretch = float(params.real("paperStretch"));
    rules.regenerate_frames = int(params.integer("paperRegenerateFrames"));
    return rules;
}
std::vector<sim::PaperTextures> object_papers(const config::ParamSet& params, int width, int height)
{
    std::vector<sim::PaperTextures> out;
    for (const std::string& paper : art::direction_of(params).papers())
        out.push_back(object_paper(params, paper, width, height));
    return out;
}
}  // namespace

Shot::Shot(config::ParamSet params, int width, int height, const Setup& setup)
    : m_params(std::move(params)), m_rules(stamp_rules(m_params)), m_follow(app::follows(m_params)),
      m_carry_rules(carry_rules(m_params)),
      m_disocclusion_tolerance(float(m_params.real("disocclusionTolerance"))),
      m_refresh_rate(float(m_params.real("refreshRate"))), m_input_id(setup.input_id), m_simulation(width, height, ink_params(m_params), channels(m_params))
{
    Paper paper = setup_paper(m_params, width, height, setup.paper_dir, setup.save_textures, setup.strict);
    m_warnings = std::move(paper.warnings);
    m_notes = std::move(paper.notes);
    m_paper = paper.description;
    m_simulation.set_paper(std::move(paper.textures));
    m_object_papers = object_papers(m_params, width, height);
    sim::State& st = m_simulation.mutable_state();
    if (m_follow)
        st.carry_along();
    else if (!m_object_papers.empty())  // (kept apart: each frame blends the objects' papers over it)
        st.own_paper = sim::PaperTextures{st.grain, st.alum, st.pinning, st.relief};
}

namespace {
/// The checkpoint's state, once it is known to continue this shot.
sim::State checked(io::LoadedCheckpoint& checkpoint, const config::ParamSet& params, const std::string& input_id,
                   int width, int height)
{
    check_resumable(checkpoint.info, checkpoint.path, state_parameters(params),
                    input_id.empty() ? checkpoint.info.input : input_id);
    const sim::State& st = checkpoint.state;
    if (!(st.channels == channels(params)))
        throw Error(ErrorKind::config, checkpoint.path + " holds the pigments in another layout than this shot "
                                                         "carries (a palette's shot written by an earlier InkPlay, "
                                                         "which carried the alpha pigment): run it again without "
                                                         "--resume");
    if (width > 0 && (st.width() != width || st.height() != height))
        throw Error(ErrorKind::config, format("{} is {}x{}, the input {}x{}", checkpoint.path, st.width(), st.height(),
                                              width, height));
    return std::move(checkpoint.state);
}
}  // namespace

Shot::Shot(config::ParamSet params, io::LoadedCheckpoint checkpoint, const std::string& input_id, int width,
           int height)
    : m_params(std::move(params)), m_rules(stamp_rules(m_params)), m_follow(app::follows(m_params)),
      m_carry_rules(carry_rules(m_params)),
      m_disocclusion_tolerance(float(m_params.real("disocclusionTolerance"))), m_resumed(true),
      m_refresh_rate(float(m_params.real("refreshRate"))), m_input_id(input_id.empty() ? checkpoint.info.input : input_id),
      m_position{checkpoint.info.next_frame, checkpoint.info.steps_done, checkpoint.info.last_written},
      m_simulation(checked(checkpoint, m_params, input_id, width, height), ink_params(m_params)),
      m_object_papers(object_papers(m_params, this->width(), this->height()))
{
    if (!m_object_papers.empty() && !m_follow && !m_simulation.state().own_paper)
        throw Error(ErrorKind::config, checkpoint.path + " holds no paper of the shot's own to blend the objects' "
                                                         "papers over (made without papers per object)");
}

void Shot::deposit(const sim::FramePixels& pixels)
{
    const int w = pixels.rgb[0].width(), h = pixels.rgb[0].height();
    if (w != width() || h != height())
        throw Error(ErrorKind::usage,
                    format("a frame of {}x{} cannot be deposited on a {}x{} simulation", w, h, width(), height()));
    sim::Stamp stamp = sim::build_stamp(pixels, m_rules, m_simulation.state().channels);
    m_simulation.direct(pixels.site);  // (a copy: the pixels are the caller's)
    if (!m_object_papers.empty())
        sim::blend_papers(m_simulation.mutable_state(), m_object_papers, pixels.papers);
    if (m_follow) {
        sim::State& st = m_simulation.mutable_state();
        image::Plane alpha = sim::resolve_alpha(pixels, m_rules);
        // (where the state lags the screen, the frame lands where its sites show it)
        std::vector<image::Plane*> lands = {&stamp.water, &alpha};
        for (image::Plane& c : stamp.conc)
            lands.push_back(&c);
        if (stamp.velocity)
            lands.insert(lands.end(), {&(*stamp.velocity)[0], &(*stamp.velocity)[1]});
        sim::screen_to_sites(*st.carried, lands);
        sim::follow_deposit(st, stamp, alpha, m_refresh_rate);
    }
    m_simulation.deposit(stamp);
}

std::optional<std::string> Shot::carry_to(int number, sim::FramePixels& pixels)
{
    if (!m_follow || !pixels.motion)
        return std::nullopt;
    std::optional<std::string> note;
    if (m_vectors_number || m_resumed) {  // (a new shot's first frame has nothing to carry)
        const bool consecutive = m_vectors_number == number - 1;
        if (!consecutive)
            note = format("frame {}: the frame before it has no input; the paper is carried by frame {}'s vectors "
                          "alone",
                          number, number);
        if (auto c = motion::carry_between(consecutive ? &*m_vectors : nullptr, *pixels.motion,
                                           m_disocclusion_tolerance))
            sim::carry_state(m_simulation.mutable_state(), std::move(*c), m_carry_rules);
    }
    m_vectors = std::move(pixels.motion);
    pixels.motion.reset();
    m_vectors_number = number;
    return note;
}

void Shot::recall_vectors(int number, sim::FrameVectors vectors)
{
    m_vectors = std::move(vectors);
    m_vectors_number = number;
}

void Shot::step(int steps)
{
    const long long n = steps < 0 ? m_params.integer("stepsPerFrame") : steps;
    for (long long s = 0; s < n; ++s)
        m_simulation.step();
}

sim::Rendered Shot::render() const
{
    sim::Rendered out = sim::render(m_simulation.state(), m_simulation.params());
    image::separate_ink_layer(out.rgba);  // the host composites it, as a compositor does the CLI's frames
    return out;
}

void Shot::save_checkpoint(const std::string& path) const
{
    const sim::State& st = m_simulation.state();
    io::write_checkpoint(path, st,
                         {st.step, m_position.next_frame, m_position.steps_done, state_parameters(m_params), m_input_id,
                          m_position.last_written});
}

}  // namespace inkplay::app
