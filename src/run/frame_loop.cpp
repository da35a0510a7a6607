#include "run/frame_loop.h"

#include "run/frame_read_ahead.h"
#include "app/frame_sink.h"
#include "app/frame_source.h"
#include "run/frame_writer_thread.h"
#include "app/ink_params.h"
#include "run/interrupt.h"
#include "run/keyboard.h"
#include "run/memory_estimate.h"
#include "app/shot.h"
#include "app/shot_checkpoint.h"
#include "run/thumbnail.h"
#include "color/color_pipeline.h"
#include "common/error.h"
#include "io/output_lock.h"
#include "io/sequence.h"
#include "motion/vectors.h"
#include "sim/render.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>

namespace inkplay::app {

using OIIO::Strutil::fmt::format;
namespace fs = OIIO::Filesystem;

namespace {

/// What a run does, decided before anything is read: the input, the frames and their
/// steps, where they go.
struct ShotPlan {
    std::string input_arg;
    io::InputSpec input;
    std::string out_pattern;
    std::vector<io::ScheduledFrame> schedule;
    const io::ScheduledFrame* first = nullptr;  ///< the first frame with an input: it sets the size
    std::string checkpoint;                     ///< beside the output
    std::string input_id;                       ///< what the checkpoints record of the input
};

ShotPlan plan_shot(const Job& job)
{
    const config::ParamSet& params = job.params;
    ShotPlan plan;
    plan.input_arg = !job.input.empty() ? job.input : params.path("tiff_in");
    if (plan.input_arg.empty())
        throw Error(ErrorKind::usage, "no input: give an image or pattern, or set tiff_in in the config" +
                                          (job.config_file.empty() ? std::string() : " (" + job.config_file + ")"));
    const bool pipeline = !job.output.empty();
    plan.out_pattern = io::normalize_output_pattern(pipeline ? job.output : params.path("tiff_out"));
    io::ScheduleRequest request;
    request.input = io::parse_input(plan.input_arg);
    request.pipeline = pipeline;
    request.frames = job.frames;
    request.sim_step_exit = params.integer("simStepExit");
    request.steps_per_frame = int(params.integer("stepsPerFrame"));
    if (pipeline && !request.input.numbered && !io::pattern_is_numbered(plan.out_pattern) && job.frames.empty()) {
        // A single image to one un-numbered file: the frame a numbered output would
        // end with (its steps, simStepExit or 200, in whole frames), and only it.
        const long long asked = request.sim_step_exit > 0 ? request.sim_step_exit : io::kDefaultSingleImageSteps;
        const long long frames = (asked + request.steps_per_frame - 1) / request.steps_per_frame;
        request.steps_per_frame = int(std::min<long long>(frames * request.steps_per_frame, 1000000000));
        request.sim_step_exit = request.steps_per_frame;
    }
    plan.schedule = io::make_schedule(request);
    if (follows(params))
        for (size_t i = 1; i < plan.schedule.size(); ++i)
            if (plan.schedule[i].number != plan.schedule[i - 1].number + 1)
                throw Error(ErrorKind::usage,
                            format("temporal follow carries the paper from each frame to the next, but the run goes "
                                   "from frame {} to {}: give --frames without gaps or steps",
                                   plan.schedule[i - 1].number, plan.schedule[i].number));
    if (plan.schedule.size() > 1 && !io::pattern_is_numbered(plan.out_pattern))
        throw Error(ErrorKind::usage, format("output '{}' has no frame number, but the run writes {} frames "
                                             "(use e.g. out.#.exr)",
                                             plan.out_pattern, plan.schedule.size()));
    for (const auto& f : plan.schedule)
        if (f.input && (plan.first = &f))
            break;
    if (!plan.first)
        throw Error(ErrorKind::input_missing, plan.input_arg + ": none of the scheduled frames has an input file");
    plan.input = std::move(request.input);
    plan.checkpoint = checkpoint_path_for(plan.out_pattern);
    plan.input_id = plan.input.pattern + " from " + std::to_string(plan.input.first);
    return plan;
}

std::string canonical(const std::string& path)
{
    std::error_code ec;
    auto p = std::filesystem::weakly_canonical(std::filesystem::path(path), ec);
    return ec ? path : p.string();
}

/// An output name that would overwrite an input frame is refused before anything runs.
void refuse_overwriting_inputs(const ShotPlan& plan, const FrameSink& sink)
{
    std::set<std::string> inputs;
    if (plan.input.numbered)
        for (int n : plan.input.present)
            inputs.insert(canonical(plan.input.file_for(n)));
    else
        inputs.insert(canonical(plan.input.pattern));
    for (const auto& frame : plan.schedule) {
        const std::string out = sink.name_for(frame.output_number);
        if (inputs.count(canonical(out)))
            throw Error(ErrorKind::usage, "output " + out + " would overwrite an input frame; choose another -o");
    }
}

void report_start(const Job& job, const ShotPlan& plan, const FrameSource& source, const FrameSink& sink,
                  const color::ColorPipeline& colour, int width, int height, Reporter& reporter)
{
    const config::ParamSet& params = job.params;
    const bool follow = follows(params);
    const size_t bytes_per_site = sim::Simulation::bytes_per_site(ink_params(params), channels(params)) +
                                  (follow ? sim::carry_bytes_per_site() : 0) + art::direction_of(params).bytes_per_site();
    const MemoryEstimate memory = estimate_memory(width, height, bytes_per_site, sink.channel_count());
    reporter.info(format("inkplay: {}x{} sites, {} frames, {}; {} B/site for the simulation", width, height,
                         plan.schedule.size(), memory.describe(), bytes_per_site));
    const FrameSource::InputDescription input = source.describe_input(*plan.first->input, plan.first->number);
    reporter.info(format("colour: {} ({}) -> {} (working) -> {}, config {}", input.space, input.why,
                         colour.working_space(), sink.output_space(), colour.config_path()));
    if (!input.layer.empty())
        reporter.info(format("input layer: {}{}", input.layer,
                             params.text("inputLayer").empty() ? " (the file's colour layer; inputLayer names another)"
                                                               : ""));
    for (const std::string& line : input.vectors)
        reporter.info(line);
    for (const std::string& line : input.direction)
        reporter.info(line);
    for (const std::string& line : input.warnings)
        reporter.warning(line);
    if (follow && params.text("motionVectors") == "none")
        reporter.info(format("temporal follow without motion vectors (motionVectors none): nothing moves; each site "
                             "takes ink once, where a frame first covers it (a write-on), and covered ink relaxes to "
                             "the frame's colour by {:g} a frame",
                             params.real("refreshRate")));
    else if (follow)
        reporter.info(format("temporal follow: the paper moves with the {}, covered ink relaxes to the frame's colour "
                             "by {:g} a frame",
                             params.text("paperFollow") == "screen" ? "screen (it stays)" : params.text("paperFollow"),
                             params.real("refreshRate")));
    else if (params.text("motionVectors") != "none")
        reporter.warning("motionVectors is set but temporal is accumulate: the motion vectors are not read (set "
                         "temporal=follow)");
}

/// The output folder (made if missing, as a farm's Write node does), without the temp
/// files of this host's killed runs, locked for this run (one run per output pattern:
/// a requeued task beside its ghost would mix their frames).
std::unique_ptr<io::OutputLock> prepare_output(const Job& job, const ShotPlan& plan, const FrameSink& sink,
                                               Reporter& reporter)
{
    const std::string out_dir = fs::parent_path(sink.name_for(plan.schedule.front().output_number));
    if (!out_dir.empty() && !fs::is_directory(out_dir)) {
        std::error_code ec;
        std::filesystem::create_directories(out_dir, ec);
        if (ec)
            throw Error(ErrorKind::output, out_dir + ": cannot create the output folder: " + ec.message());
        reporter.info("created the output folder " + out_dir);
    }
    for (const auto& stale : io::remove_stale_temp_files(out_dir))
        reporter.info("removed " + stale + " (left by a run that was killed while writing)");
    if (!job.write_output && job.checkpoint_every == 0)
        return nullptr;
    std::string taken_over;
    auto lock = std::make_unique<io::OutputLock>(
        lock_path_for(plan.out_pattern),
        format("parameters {:016x}, writing {}", OIIO::Strutil::strhash(state_parameters(job.params)),
               plan.out_pattern),
        &taken_over);
    if (!taken_over.empty())
        reporter.info(taken_over);
    return lock;
}

/// The checkpoint --resume or --resume-from names, read and verified.
io::LoadedCheckpoint checkpoint_to_resume(const Job& job, const ShotPlan& plan)
{
    if (!job.resume_from.empty()) {
        auto [state, info] = io::read_checkpoint(job.resume_from);
        return {job.resume_from, std::move(state), std::move(info)};
    }
    std::string rejected;
    auto loaded = io::load_newest_checkpoint(plan.checkpoint, rejected);
    if (!loaded)
        throw Error(ErrorKind::input_missing,
                    "--resume: no valid checkpoint " + plan.checkpoint + (rejected.empty() ? "" : " (" + rejected + ")"));
    return std::move(*loaded);
}

/// A shot opened, new or resumed, and the schedule index it starts at.
struct OpenedShot {
    Shot shot;
    size_t start = 0;
};

OpenedShot open_shot(const Job& job, const ShotPlan& plan, const FrameSink& sink, int width, int height,
                     Reporter& reporter)
{
    if (!job.resume && job.resume_from.empty()) {
        Shot::Setup setup;
        setup.paper_dir = fs::parent_path(sink.name_for(plan.schedule.front().output_number));
        setup.save_textures = true;
        setup.strict = job.farm;
        setup.input_id = plan.input_id;
        OpenedShot opened{Shot(job.params, width, height, setup), 0};
        reporter.info("paper: " + opened.shot.paper_description());
        for (const auto& w : opened.shot.warnings())
            reporter.warning(w);
        for (const auto& n : opened.shot.notes())
            reporter.info(n);
        opened.shot.set_position({plan.schedule.front().number, 0, std::nullopt});
        return opened;
    }
    io::LoadedCheckpoint loaded = checkpoint_to_resume(job, plan);
    const std::string from = loaded.path;
    const long long step = loaded.info.step;
    OpenedShot opened{Shot(job.params, std::move(loaded), plan.input_id, width, height), 0};
    const Shot::Position at = opened.shot.position();
    while (opened.start < plan.schedule.size() && plan.schedule[opened.start].number != at.next_frame)
        ++opened.start;
    if (opened.start == plan.schedule.size())
        throw Error(ErrorKind::usage, format("{} continues at frame {}, which this run does not include (use "
                                             "--frames from {})",
                                             from, at.next_frame, at.next_frame));
    // A checkpoint is written once every frame before it is on the disk: they must
    // still be there (a run killed before, or an output folder changed since).
    std::vector<std::string> before;
    if (job.write_output) {
        for (size_t i = 0; i < opened.start; ++i)
            before.push_back(sink.name_for(plan.schedule[i].output_number));
        if (at.last_written)  // (named by this run's pattern: its folder may be another)
            before.push_back(sink.name_for(*at.last_written));
    }
    // Only a run from the shot's start has the state such a frame was made from (a
    // chunk continues a shot another task began), so it is not redone here.
    for (const std::string& name : before)
        if (const auto broken = io::decode_failure(name))
            throw Error(ErrorKind::input_missing, format("cannot resume from {}: {}, written before it, is missing or "
                                                         "does not decode ({}): run the frames again without --resume",
                                                         from, name, *broken));
    reporter.info(format("resuming from {}: step {}, frame {}", from, step, at.next_frame));
    return opened;
}

/// The frames of a shot from one schedule index on: each one's input read ahead and
/// deposited, its steps run (keys, signals and checkpoints between them), its output
/// captured and handed to the writer's thread, in order.
class FrameLoop {
public:
    FrameLoop(const Job& job, const ShotPlan& plan, Shot& shot, const FrameSource& source, const FrameSink& sink,
              Reporter& reporter)
        : m_job(job), m_plan(plan), m_shot(shot), m_source(source), m_sink(sink), m_reporter(reporter),
          m_writer(
              sink,
              [this](const std::string& name, int number) {
                  {
                      std::lock_guard lock(m_written_mutex);
                      m_last_written = number;
                  }
                  m_reporter.progress(++m_done, total(), fs::filename(name), number);
              },
              [this](int number, const std::string& why) { m_reporter.frame_failed(number, why); }),
          m_read_ahead(source, shot.width(), shot.height())
    {
        if (m_keyboard.interactive()) {
            std::string keys;
            for (size_t i = 0; i < 10 && i < sim::aov_names().size(); ++i)
                keys += format("{}{} {}", i ? ", " : "", i, sim::aov_names()[i]);
            m_reporter.info("keys: " + keys + " (shown for the next step)");
        }
    }

    void run(size_t start, sim::FramePixels first_pixels)
    {
        if (m_source.reads_motion() && start < m_plan.schedule.size())
            recall_vectors_before(m_plan.schedule[start]);
        if (m_source.directs() && start < m_plan.schedule.size())
            recall_direction(m_plan.schedule[start]);
        for (size_t index = start; index < m_plan.schedule.size(); ++index) {
            const io::ScheduledFrame& frame = m_plan.schedule[index];
            const int first_step = index == start ? m_shot.position().steps_done : 0;  // resumed inside it
            try {
                if (interrupt_signal() && m_job.checkpoint_every > 0)
                    checkpoint(frame.number, first_step);
                throw_if_interrupted();
                if (first_step == 0)  // (a resumed frame was deposited before)
                    deposit(frame, &frame == m_plan.first ? std::optional(std::move(first_pixels)) : std::nullopt);
                if (index + 1 < m_plan.schedule.size() && m_plan.schedule[index + 1].input)  // read while this frame simulates
                    m_read_ahead.prefetch(*m_plan.schedule[index + 1].input, m_plan.schedule[index + 1].number);
                run_steps(frame, first_step);
                output(frame);
            } catch (const Error& e) {
                if (e.kind() == ErrorKind::interrupted)  // a pre-emption, not a failure: resumable
                    m_reporter.frame_interrupted(frame.output_number, e.what());
                else if (e.kind() != ErrorKind::output)  // the writer reported its own frame
                    m_reporter.frame_failed(frame.output_number, e.what());
                throw;
            }
        }
        m_writer.finish();
        if (m_job.checkpoint_every > 0)  // where the next chunk of the shot continues
            checkpoint(m_plan.schedule.back().number + 1, 0);
    }

private:
    int total() const { return int(m_plan.schedule.size()); }

    /// Only once every frame before it is written, synced and renamed: a run killed
    /// right after a checkpoint (SIGKILL, a lost node) resumes with no frame lost.
    void checkpoint(int next_frame, int steps_done)
    {
        m_writer.finish();
        std::lock_guard lock(m_written_mutex);
        m_shot.set_position({next_frame, steps_done, m_last_written});
        m_shot.save_checkpoint(m_plan.checkpoint);
    }

    /// A resumed shot in temporal follow carries its next frame with the vectors of the
    /// frame before it (or, resumed inside a frame, that frame's own, for the one after).
    void recall_vectors_before(const io::ScheduledFrame& frame)
    {
        if (!resumed())
            return;  // the shot's first frame: nothing before it
        const int number = m_shot.position().steps_done > 0 ? frame.number : frame.number - 1;
        if (!m_plan.input.numbered || !m_plan.input.present.count(number))
            return;
        m_shot.recall_vectors(number,
                              m_source.read_motion(m_plan.input.file_for(number), number, m_shot.width(), m_shot.height()));
    }

    bool resumed() const { return m_job.resume || !m_job.resume_from.empty(); }

    /// A resumed shot with art direction runs its next steps with the directed values
    /// of the last frame deposited before them (inside a frame: that frame's), as the
    /// uninterrupted run did: read again from that frame.
    void recall_direction(const io::ScheduledFrame& frame)
    {
        if (!resumed() || (m_shot.position().steps_done == 0 && frame.input))
            return;  // (the frame's own deposit directs its steps)
        const int last = m_shot.position().steps_done > 0 ? frame.number : frame.number - 1;
        std::optional<std::string> file;
        if (!m_plan.input.numbered) {
            file = m_plan.first->input;
        } else if (auto it = m_plan.input.present.upper_bound(last); it != m_plan.input.present.begin()) {
            file = m_plan.input.file_for(*std::prev(it));
            m_shot.direct(m_source.read(*file, *std::prev(it), m_shot.width(), m_shot.height()));
            return;
        }
        if (file && last >= 0)
            m_shot.direct(m_source.read(*file, last, m_shot.width(), m_shot.height()));
    }

    void deposit(const io::ScheduledFrame& frame, std::optional<sim::FramePixels> pixels)
    {
        if (!frame.input) {
            m_reporter.detail(format("step {}: no input", frame.number));
            return;
        }
        try {
            if (!pixels)
                pixels = m_read_ahead.take(*frame.input, frame.number);
        } catch (const Error& e) {
            const bool bad_file = e.kind() == ErrorKind::input_corrupt || e.kind() == ErrorKind::input_missing;
            if (!m_job.skip_bad_frames || !bad_file)
                throw;
            m_reporter.warning(std::string(e.what()) + "; skipped: no input this step (--skip-bad-frames)");
            m_reporter.detail(format("step {}: no input", frame.number));
            return;
        }
        if (pixels->clipped > 0 && !m_warned_clipped) {  // once a run
            m_reporter.warning(format("{}: {} colour values above 1 (brighter than the paper) are clipped; later "
                                      "frames are not counted",
                                      fs::filename(*frame.input), pixels->clipped));
            m_warned_clipped = true;
        }
        if (auto note = m_shot.carry_to(frame.number, *pixels))  // (temporal follow)
            m_reporter.warning(*note);
        m_shot.deposit(*pixels);
        pixels.reset();  // the next frame's read takes its place (one frame in, as estimated)
        m_reporter.detail(format("step {}: deposit {}", frame.number, fs::filename(*frame.input)));
    }

    void run_steps(const io::ScheduledFrame& frame, int first_step)
    {
        for (int s = first_step; s < frame.steps; ++s) {
            if (auto key = m_keyboard.poll_digit())
                m_show_map = *key;
            m_shot.step(1);
            const long long step = m_shot.simulation().state().step;
            const bool periodic = m_job.checkpoint_every > 0 && step % m_job.checkpoint_every == 0;
            if (periodic || (interrupt_signal() && m_job.checkpoint_every > 0))
                checkpoint(frame.number, s + 1);
            throw_if_interrupted();  // SIGTERM / SIGINT: stop at a step boundary
            if (m_show_map >= 0) {   // thesis 4.2.3: the map for this step, then back to normal
                m_reporter.info(terminal_thumbnail(sim::aov(m_shot.simulation().state(), sim::aov_names()[m_show_map]), 64));
                m_show_map = -1;
            }
        }
    }

    void output(const io::ScheduledFrame& frame)
    {
        const std::string name = m_sink.name_for(frame.output_number);
        if (!m_job.write_output)
            m_reporter.progress(++m_done, total(), "(not written)", frame.output_number);
        else if (m_job.skip_existing && kept(name))
            m_reporter.progress(++m_done, total(), fs::filename(name) + " (exists, kept)", frame.output_number);
        else  // frames are written on their own thread while the next ones simulate
            m_writer.push(m_sink.capture(m_shot.simulation().state(), m_shot.simulation().params(), frame.output_number));
    }

    /// --skip-existing keeps a frame only if every pixel of it decodes; one that does
    /// not (cut short by another program, a full disk under an older version) is
    /// written again.
    bool kept(const std::string& name)
    {
        if (!fs::exists(name))
            return false;
        const auto broken = io::decode_failure(name);
        if (broken)
            m_reporter.warning(format("{}: exists but does not decode ({}); written again", name, *broken));
        return !broken;
    }

    const Job& m_job;
    const ShotPlan& m_plan;
    Shot& m_shot;
    const FrameSource& m_source;
    const FrameSink& m_sink;
    Reporter& m_reporter;
    std::atomic<int> m_done = 0;  ///< counted by the writer's thread and by this one
    std::mutex m_written_mutex;
    std::optional<int> m_last_written;  ///< by the writer's thread
    Keyboard m_keyboard;
    int m_show_map = -1;  ///< the map asked for by a number key, for the next step
    bool m_warned_clipped = false;
    FrameWriterThread m_writer;  // (after what its callbacks use: destroyed first)
    FrameReadAhead m_read_ahead;
};

}  // namespace

void run_job(const Job& job, Reporter& reporter)
{
    install_interrupt_handlers();
    const ShotPlan plan = plan_shot(job);
    const color::ColorPipeline colour(color::resolve_config_path(job.colorconfig, job.shipped_colorconfig));
    const FrameSource source(job.params, colour);
    const FrameSink sink(job.params, colour, plan.out_pattern, job.aovs);
    refuse_overwriting_inputs(plan, sink);
    sim::FramePixels first_pixels = source.read(*plan.first->input, plan.first->number, 0, 0);  // it sets the size
    const int width = first_pixels.rgb[0].width(), height = first_pixels.rgb[0].height();
    report_start(job, plan, source, sink, colour, width, height, reporter);
    const auto lock = prepare_output(job, plan, sink, reporter);
    OpenedShot opened = open_shot(job, plan, sink, width, height, reporter);
    FrameLoop(job, plan, opened.shot, source, sink, reporter).run(opened.start, std::move(first_pixels));
}

}  // namespace inkplay::app
