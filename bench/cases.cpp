#include "cases.h"

#include "anchor_lbm.h"

#include "app/ink_params.h"
#include "config/param_set.h"
#include "motion/vectors.h"
#include "sim/carry.h"
#include "sim/fast/kernels.h"
#include "sim/paper.h"
#include "sim/palette_fit.h"
#include "sim/paper_blend.h"
#include "sim/simulation.h"
#include "sim/traffic.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

namespace inkplay::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

/// Median seconds per call of `step` over `reps` repetitions of `per_rep` calls.
double time_per_step(const std::function<void()>& step, int reps, int per_rep)
{
    step();  // warm-up: page faults, caches
    std::vector<double> times;
    for (int r = 0; r < reps; ++r) {
        const auto t0 = Clock::now();
        for (int i = 0; i < per_rep; ++i)
            step();
        times.push_back(seconds_since(t0) / per_rep);
    }
    return median(times);
}

/// Steps timed in turns, `per_round` calls of each a round (a first round a warm-up):
/// each one's seconds per call, round by round, and its ratio to the first step's in
/// the same round (the machine's drift falls on all of them alike).
struct InTurns {
    std::vector<std::vector<double>> times, ratios;
};
InTurns in_turns(const std::vector<std::function<void()>>& steps, int rounds, int per_round)
{
    InTurns t{std::vector<std::vector<double>>(steps.size()), std::vector<std::vector<double>>(steps.size())};
    for (int round = -1; round < rounds; ++round) {
        std::vector<double> now;
        for (const auto& step : steps) {
            const auto t0 = Clock::now();
            for (int i = 0; i < per_round; ++i)
                step();
            now.push_back(seconds_since(t0) / per_round);
        }
        if (round < 0)
            continue;
        for (size_t i = 0; i < steps.size(); ++i) {
            t.times[i].push_back(now[i]);
            t.ratios[i].push_back(now[i] / now[0]);
        }
    }
    return t;
}

/// The lower quartile, the median and the upper quartile.
std::array<double, 3> quartiles(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return {v[v.size() / 4], v[v.size() / 2], v[(3 * v.size()) / 4]};
}

sim::InkParams bench_params()
{
    sim::InkParams p = app::ink_params(config::ParamSet());
    p.epsilon_s = 1e-5f;  // stays wet for the whole measurement
    p.initial_velocity[0] = 0.05f;
    p.initial_velocity[1] = 0.02f;
    return p;
}

/// Water everywhere `inside(x, y)` says, on textured paper, flowing.
bool g_reference = false;  // --reference: the plain phases instead of the fast kernels
int g_tile_height = 0;     // --tile-height: the full and stroke10 cases' tiles (0: the scheduler's)

sim::Simulation wet_simulation(int w, int h, const std::function<bool(int, int)>& inside,
                               const sim::InkParams& params = bench_params(), sim::Channels channels = {})
{
    sim::Simulation sim(w, h, params, channels);
    sim.set_reference_path(g_reference);
    if (g_tile_height > 0)
        sim.set_tiling(sim::Simulation::kTileWidth, g_tile_height);
    sim.set_paper(sim::generate_paper(w, h, 1, sim::PaperRecipe{}));
    sim::Stamp stamp(w, h, channels);
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const bool wet = inside(x, y);
            stamp.water.at(x, y) = wet ? 1.f : 0.f;
            for (int c = 0; c < channels.count(); ++c)
                stamp.conc[c].at(x, y) = wet ? 0.5f : 0.f;
        }
    });
    sim.deposit(stamp);
    for (int i = 0; i < 3; ++i)
        sim.step();
    return sim;
}

Result make(const std::string& name, int w, int h, int threads, double step_seconds, double bytes)
{
    Result r;
    r.name = name;
    r.width = w;
    r.height = h;
    r.threads = threads;
    r.mlups = double(w) * h / step_seconds / 1e6;
    r.bytes_per_site = bytes;
    r.gbps = r.mlups * 1e6 * bytes / 1e9;
    return r;
}

/// The note of a case run with other tiles than the scheduler's.
Result tiled(Result r)
{
    if (g_tile_height > 0)
        r.note += OIIO::Strutil::fmt::format("  (tiles {}x{})", sim::Simulation::kTileWidth, g_tile_height);
    return r;
}

Result full_case(int w, int h, int threads, bool quick)
{
    sim::Simulation sim = wet_simulation(w, h, [](int, int) { return true; });
    const double t = time_per_step([&] { sim.step(); }, quick ? 3 : 5, quick ? 2 : std::max(2, int(2e7 / (w * h))));
    return tiled(make("full", w, h, threads, t, sim::bytes_per_site_step({}, !g_reference, g_tile_height)));
}

Result stroke_case(int w, int h, int threads, bool quick)
{
    // An ellipse covering 10 % of the frame.
    const double a = w * 0.3, b = h * 0.1 / (0.3 * M_PI) * 1.0;
    sim::Simulation sim = wet_simulation(w, h, [&](int x, int y) {
        const double dx = (x - w / 2.0) / a, dy = (y - h / 2.0) / b;
        return dx * dx + dy * dy <= 1.0;
    });
    const double t = time_per_step([&] { sim.step(); }, quick ? 3 : 5, quick ? 2 : 6);
    Result r = make("stroke10", w, h, threads, t, sim::bytes_per_site_step({}, !g_reference, g_tile_height));
    r.note = OIIO::Strutil::fmt::format("  ({:.1f} % wet)", 100.0 * a * b * M_PI / (double(w) * h));
    return tiled(r);
}

/// A case's step with what it steps kept alive (to be timed in turns with another), and
/// the bytes a site it moves.
struct Stepper {
    std::function<void()> step;
    double bytes = 0;
};

/// The anchor (anchor_lbm.h) on the fully wet state's lattice and paper: first its two
/// versions compared bit for bit on a small canvas (the bench stops if they differ),
/// then the fused one's step.
Stepper anchor_stepper(int w, int h, bool quick)
{
    auto state_of = [](const sim::Simulation& sim) {
        const sim::State& st = sim.state();
        AnchorState a;
        a.f = sim::Plane(st.width(), 9 * st.height());
        for (int y = 0; y < st.height(); ++y)
            for (int i = 0; i < sim::d2q9::q; ++i)
                std::copy(st.f[size_t(i)].row(y), st.f[size_t(i)].row(y) + st.width(), a.f.row(9 * y + i));
        a.rho = st.rho, a.ux = st.ux, a.uy = st.uy, a.kappa = st.kappa, a.relief = st.relief;
        return a;
    };
    const sim::InkParams ip = bench_params();
    AnchorParams p;
    p.rho0 = ip.rho0, p.alpha = ip.alpha, p.omega = ip.omega, p.speed_limit = sim::kMaxLatticeSpeed;
    p.epsilon_s = ip.epsilon_s, p.epsilon_b = ip.epsilon_b, p.epsilon_relief = ip.epsilon_relief;
    p.speed_scale = ip.speed_scale;
    {
        // (a stain, not a flood: dry sites, edges facing dry paper, evaporation at work)
        sim::Simulation small =
            wet_simulation(72, 58, [](int x, int y) { return (x - 30) * (x - 30) + (y - 28) * (y - 28) < 400; });
        AnchorParams checked = p;
        checked.epsilon_s = 2e-4f, checked.epsilon_b = 1e-3f;
        const std::string differs = anchor_self_check(state_of(small), checked, quick ? 20 : 60);
        if (!differs.empty())
            throw std::runtime_error("the anchor's fused sweep is not its plain version: " + differs);
    }
    struct Both {
        AnchorState a, b;
    };
    auto both = std::make_shared<Both>();
    both->a = state_of(wet_simulation(w, h, [](int, int) { return true; }));
    both->b = both->a;
    // Read: f, kappa, relief, the starting rho; written: f, rho, ux, uy.
    return {[both, p] {
                constexpr int band = 16;
                AnchorState &a = both->a, &b = both->b;
                fused_step(a, b, p, band);
                std::swap(a.f, b.f), std::swap(a.rho, b.rho), std::swap(a.ux, b.ux), std::swap(a.uy, b.uy);
            },
            (9 + 3 + 9 + 3) * 4.0};
}

/// Plain LBM: collision, streaming (no blocking) and the macroscopic update alone, as
/// the fast path runs them (or the plain phases, --reference).
Stepper lbm_stepper(int w, int h)
{
    struct Lbm {
        sim::Simulation sim;
        sim::Scratch scratch; // the plain pull's second lattice
        std::vector<sim::fast::TileRow> bands;
    };
    auto lbm = std::make_shared<Lbm>(Lbm{wet_simulation(w, h, [](int, int) { return true; }), {}, {}});
    sim::State& st = lbm->sim.mutable_state();
    st.kappa.fill(0.f);
    st.pinned.fill(0);
    if (g_reference)
        lbm->scratch.need_lattice(w, h);
    // The fast path's passes must see the same bands: fixed ones, whole rows of 16.
    for (int y = 0; y < h; y += 16) {
        sim::fast::TileRow band;
        band.ty = y / 16;
        band.tiles = {sim::Tile{0, w, y, std::min(h, y + 16)}};
        band.index = {0};
        lbm->bands.push_back(band);
    }
    double bytes = 0;
    for (const auto& phase : sim::step_traffic({}, false))
        if (g_reference && (phase.phase == "collide" || phase.phase == "stream" || phase.phase == "macroscopic"))
            bytes += phase.total();
    if (!g_reference) {  // sim/traffic.cpp's accounting of the fast sweep, without blocking, bands of 16 rows
        const double f = 4, q = sim::d2q9::q, mask = 1, band = 16;
        bytes += f + f + mask + q * f  // the sweep reads rho (collision), kappa, pinned, f
                 + q * f               // f in place
                 + 2 * 3 * f;          // rho, ux, uy fresh (and their write-allocate)
        bytes += (f + 2 * q * f) / band;                  // the bands' last rows collided apart
        bytes += (q * f + q * f + 2 * 3 * f) / band;      // and their macroscopic update
    }
    return {[lbm, w, h] {
                sim::State& st = lbm->sim.mutable_state();
                const sim::InkParams& p = lbm->sim.params();
                auto rows = [&](auto&& phase) {  // bands of 16 rows, as the tile scheduler cuts them
                    tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& r) {
                        sim::TileBooks books;
                        phase(sim::Tile{0, w, r.begin(), r.end()}, books);
                    });
                };
                auto for_each_band = [&](auto&& phase) {
                    tbb::parallel_for(size_t(0), lbm->bands.size(), [&](size_t b) {
                        sim::TileBooks books;
                        phase(lbm->bands[b], books);
                    });
                };
                if (g_reference) {  // the plain phases, one pass each
                    rows([&](sim::Tile t, sim::TileBooks&) { sim::collide(st, p, t); });
                    rows([&](sim::Tile t, sim::TileBooks&) { sim::stream(st, p, lbm->scratch, t); });
                    std::swap(st.f, lbm->scratch.f);
                    rows([&](sim::Tile t, sim::TileBooks& b) { sim::macroscopic(st, p, t, b); });
                } else {  // as the fast path runs them: one sweep per band, its last row apart
                    for_each_band([&](const sim::fast::TileRow& band, sim::TileBooks&) {
                        sim::fast::collide(st, p, sim::fast::last_row(band.tiles[0]));
                    });
                    const auto lattice = sim::fast::streamed_lattice(st);
                    for_each_band([&](const sim::fast::TileRow& band, sim::TileBooks& b) {
                        sim::fast::stream_band(st, p, lattice, st.rho_prev, band, &b, false);
                    });
                    for_each_band([&](const sim::fast::TileRow& band, sim::TileBooks& b) {
                        sim::fast::macroscopic(st, lattice, st.rho_prev, p, sim::fast::last_row(band.tiles[0]), b);
                    });
                    sim::fast::rename_streamed_planes(st);
                    std::swap(st.rho, st.rho_prev);
                }
            },
            bytes};
}

/// The `lbm` case and the anchor at w x h, timed in turns (a step of each a round, or
/// enough steps for ~20 million site updates on a small canvas): the lbm case's ratio
/// to the anchor is the median of the rounds' ratios, with its quartiles.
std::vector<Result> lbm_cases(int w, int h, int threads, bool quick)
{
    const Stepper anchor = anchor_stepper(w, h, quick), lbm = lbm_stepper(w, h);
    const int per_round = quick ? 1 : std::max(1, int(2e7 / (double(w) * h)));
    const InTurns t = in_turns({anchor.step, lbm.step}, quick ? 3 : 24, per_round);
    const auto ratio = quartiles(t.ratios[1]);
    Result l = make("lbm", w, h, threads, median(t.times[1]), lbm.bytes);
    // (the ratio of rates: the anchor's time over the lbm case's)
    l.note = OIIO::Strutil::fmt::format("  ({:.2f} of the anchor, quartiles {:.2f}-{:.2f}, {} rounds in turns)",
                                        1 / ratio[1], 1 / ratio[2], 1 / ratio[0], t.ratios[1].size());
    Result a = make("anchor", w, h, threads, median(t.times[0]), anchor.bytes);
    a.note = "  (fused sweep, bands of 16 rows, the same bits as its plain version; no software prefetch (nothing on "
             "the machines measured), no streaming stores)";
    return {l, a};
}

/// #12's second measure: the full step at HD against the anchor's rate at 4K, timed in
/// turns (a step of the anchor, then four of the HD step: about the same time): the
/// median of the rounds' ratios of rates, with its quartiles.
std::string full_against_anchor(bool quick)
{
    const int w = quick ? 192 : 1920, h = quick ? 108 : 1080, aw = quick ? 384 : 3840, ah = quick ? 216 : 2160;
    const Stepper anchor = anchor_stepper(aw, ah, quick);
    sim::Simulation sim = wet_simulation(w, h, [](int, int) { return true; });
    const InTurns t = in_turns({anchor.step, [&] { sim.step(); }}, quick ? 3 : 24, 4);
    std::vector<double> rates;  // (the full step's sites a second over the anchor's)
    for (double r : t.ratios[1])
        rates.push_back(double(w) * h / (double(aw) * ah) / r);
    const auto q = quartiles(rates);
    return OIIO::Strutil::fmt::format("  ({:.2f} of the anchor's rate at {}x{}, quartiles {:.2f}-{:.2f}, {} rounds in "
                                      "turns)",
                                      q[1], aw, ah, q[0], q[2], rates.size());
}

/// The CLI on an EXR sequence, with and without writing the output.
std::vector<Result> e2e_cases(int w, int h, int threads, const std::string& inkplay)
{
    namespace fs = OIIO::Filesystem;
    const std::string dir = fs::temp_directory_path() + "/inkplay-bench-" + std::to_string(::getpid());
    fs::create_directory(dir);
    const int frames = 8;
    std::vector<float> px(size_t(w) * h * 4);
    for (int n = 1; n <= frames; ++n) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const double dx = (x - w * (0.2 + 0.07 * n)) / (0.05 * w), dy = (y - h / 2.0) / (0.1 * h);
                const float a = dx * dx + dy * dy <= 1 ? 1.f : 0.f;
                float* p = &px[(size_t(y) * w + x) * 4];
                p[0] = p[1] = 0.2f * a;
                p[2] = 0.4f * a;
                p[3] = a;
            }
        OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::HALF);
        auto out = OIIO::ImageOutput::create("exr");
        const std::string name = OIIO::Strutil::fmt::format("{}/in.{:04d}.exr", dir, n);
        out->open(name, spec);
        out->write_image(OIIO::TypeFloat, px.data());
        out->close();
    }
    // The two runs alternate, so that drift on a shared machine falls on both alike.
    std::vector<double> times[2];  // [0] written, [1] output off
    bool failed = false;
    for (int rep = 0; rep < 5 && !failed; ++rep)
        for (int off = 0; off < 2 && !failed; ++off) {
            const std::string cmd = OIIO::Strutil::fmt::format(
                "'{}' '{}/in.#.exr' -o '{}/out.#.exr' -q --threads {} --set simStepExit=0 --set stepsPerFrame=3{}",
                inkplay, dir, dir, threads, off ? " --no-output" : "");
            const auto t0 = Clock::now();
            if (std::system((cmd + " 2>/dev/null").c_str()) != 0) {  // (quiet: the blank-paper warning)
                std::fprintf(stderr, "inkplay-bench: failed: %s\n", cmd.c_str());
                failed = true;
            }
            times[off].push_back(seconds_since(t0) / (frames * 3));
        }
    std::vector<Result> results;
    for (int off = 0; off < 2 && !failed; ++off) {
        const double t = median(times[off]);
        Result r = make(off ? "e2e_nowrite" : "e2e", w, h, threads, t, sim::bytes_per_site_step());
        r.note = OIIO::Strutil::fmt::format("  ({:.1f} steps/s, EXR {})", 1.0 / t, off ? "not written" : "written");
        results.push_back(r);
    }
    fs::remove_all(dir);
    return results;
}

/// The generated paper of each preset at w x h (sim/paper.h), once per shot: its time
/// as MLUPS of the canvas, and in fully wet steps of the same canvas measured here.
std::vector<Result> paper_cases(int w, int h, int threads, bool quick)
{
    sim::Simulation wet = wet_simulation(w, h, [](int, int) { return true; });
    const double step = time_per_step([&] { wet.step(); }, 3, quick ? 1 : 3);
    std::vector<Result> results;
    for (const char* preset : {"xuan", "sized-xuan", "cold-press", "hot-press"}) {
        const config::ParamSet params = config::resolve_params("", {std::string("paper=") + preset});
        const sim::PaperRecipe recipe = app::paper_recipe(params);
        const double t = time_per_step([&] { (void)sim::generate_paper(w, h, 1, recipe); }, quick ? 3 : 5, 1);
        Result r = make("paper", w, h, threads, t, 0);
        r.note = OIIO::Strutil::fmt::format("  ({}: {:.0f} ms = {:.1f} fully wet steps)", preset, 1e3 * t, t / step);
        results.push_back(r);
    }
    return results;
}

/// Backward vectors (and forward ones, as Blender writes both) of a camera turning by
/// 0.2 degrees and zooming by 0.3 % about the centre, panning 3.5 px, with a disc of
/// content moving its own way: every kind of site a shot has (carried, from outside the
/// frame, uncovered behind the disc).
sim::FrameVectors moving_vectors(int w, int h, double disc_x)
{
    sim::FrameVectors v;
    v.primary = {sim::Plane(w, h), sim::Plane(w, h)};
    v.reverse = sim::Field{sim::Plane(w, h), sim::Plane(w, h)};
    const double angle = 0.2 * M_PI / 180, scale = 1.003, r = h / 5.0;
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const double cx = x - w / 2.0, cy = y - h / 2.0;
            double bx = scale * (std::cos(angle) * cx - std::sin(angle) * cy) - cx - 3.5;
            double by = scale * (std::sin(angle) * cx + std::cos(angle) * cy) - cy;
            if (std::hypot(x - disc_x, y - h / 2.0) < r)
                bx = -12, by = 4;
            v.primary.dx.at(x, y) = float(bx);
            v.primary.dy.at(x, y) = float(by);
            v.reverse->dx.at(x, y) = float(-bx);
            v.reverse->dy.at(x, y) = float(-by);
        }
    });
    return v;
}

/// Temporal follow's transport between two frames of an HD shot: the carry computed from
/// both frames' vectors (motion/vectors.h), the state and the paper carried
/// (sim/carry.h), in fully wet steps measured here; for a fully wet state (the worst
/// case) and one wet over a tenth of the frame (stroke10's ellipse: the rows its water
/// does not reach carry only the ink, the fixture and the paper).
std::vector<Result> follow_cases(int w, int h, int threads, bool quick)
{
    sim::Simulation sim = wet_simulation(w, h, [](int, int) { return true; });
    const double a = w * 0.3, b = h * 0.1 / (0.3 * M_PI);
    sim::Simulation stroke = wet_simulation(w, h, [&](int x, int y) {
        const double dx = (x - w / 2.0) / a, dy = (y - h / 2.0) / b;
        return dx * dx + dy * dy <= 1.0;
    });
    sim.mutable_state().carry_along();
    stroke.mutable_state().carry_along();
    const sim::FrameVectors before = moving_vectors(w, h, w * 0.4), now = moving_vectors(w, h, w * 0.4 + 12);
    // In rounds, as the CLI runs them: a fully wet step, the carry found, then handed to
    // the state (its vectors become the state's record of the motion); a copy of it,
    // untimed, carries the stroke. Each part is stated as the median of its ratios to
    // the step of its own round (the VM's drift falls on both) and its median time.
    std::vector<double> steps, finds, transports, partlies;
    std::vector<double> find_steps, transport_steps, both_steps, partly_steps, partly_both_steps;
    for (int r = 0; r <= (quick ? 3 : 9); ++r) { // (the first a warm-up)
        auto t0 = Clock::now();
        sim.step();
        const double step = seconds_since(t0);
        t0 = Clock::now();
        std::optional<sim::Carry> carry = motion::carry_between(&before, now, 1.f);
        const double find = seconds_since(t0);
        sim::Carry copy = *carry;
        t0 = Clock::now();
        sim::carry_state(sim.mutable_state(), std::move(*carry), sim::CarryRules{});
        const double transport = seconds_since(t0);
        t0 = Clock::now();
        sim::carry_state(stroke.mutable_state(), std::move(copy), sim::CarryRules{});
        const double partly = seconds_since(t0);
        if (r == 0)
            continue;
        steps.push_back(step), finds.push_back(find), transports.push_back(transport), partlies.push_back(partly);
        find_steps.push_back(find / step), transport_steps.push_back(transport / step);
        both_steps.push_back((find + transport) / step), partly_steps.push_back(partly / step);
        partly_both_steps.push_back((find + partly) / step);
    }
    const double find = median(finds), transport = median(transports), partly = median(partlies);
    std::vector<Result> results;
    const struct {
        const char* what;
        double t, steps;
    } parts[] = {{"vectors to carry", find, median(find_steps)},
                 {"carry the state and paper", transport, median(transport_steps)},
                 {"both", find + transport, median(both_steps)},
                 {"carry, wet over a tenth", partly, median(partly_steps)},
                 {"both, wet over a tenth", find + partly, median(partly_both_steps)}};
    for (const auto& part : parts) {
        Result r = make("follow", w, h, threads, part.t, 0);
        r.note = OIIO::Strutil::fmt::format("  ({}: {:.1f} ms = {:.2f} fully wet steps; the step {:.1f} ms)", part.what,
                                            1e3 * part.t, part.steps, 1e3 * median(steps));
        results.push_back(r);
    }
    return results;
}

/// Pigments' cost (docs/pigments.md): the fully wet HD step carrying N = 1, 3, 6 of a
/// palette's pigments (their settling and lifting included) against today's C, M, Y
/// without a palette. Steps in turns, one of each case a round, each case's time the
/// ratio to the C, M, Y step of its own round (the machine's drift falls on both), the
/// median over the rounds with its quartiles; a second C, M, Y shot, measured the same
/// way, gives the noise (the A/A band).
std::vector<Result> pigment_cases(int w, int h, int threads, bool quick)
{
    const char* library[] = {"french-ultramarine", "burnt-umber", "hansa-yellow",
                             "quinacridone-rose", "cerulean-blue", "phthalo-green"};
    struct Case {
        int n;
        bool palette;
        std::vector<double> times, ratios;
        /// A palette's shot that accumulates carries no alpha pigment (sim/channels.h).
        sim::Channels channels() const { return {n, !palette}; }
    };
    std::vector<Case> cases = {
        {3, false, {}, {}}, {3, false, {}, {}}, {1, true, {}, {}}, {3, true, {}, {}}, {6, true, {}, {}}};
    std::vector<sim::Simulation> sims;
    for (const Case& c : cases) {
        sim::InkParams p = bench_params();
        if (c.palette) {
            auto palette = std::make_shared<sim::Palette>();
            for (int i = 0; i < c.n; ++i)
                palette->pigments.push_back(*sim::find_pigment(library[i]));
            p.palette = palette;
            p.pigment_rate = 0.5f;
        }
        sims.push_back(wet_simulation(w, h, [](int, int) { return true; }, p, c.channels()));
    }
    std::vector<std::function<void()>> steps;
    for (sim::Simulation& sim : sims)
        steps.push_back([&sim] { sim.step(); });
    const InTurns t = in_turns(steps, quick ? 2 : 24, 1);
    for (size_t i = 0; i < cases.size(); ++i)
        cases[i].times = t.times[i], cases[i].ratios = t.ratios[i];
    std::vector<Result> results;
    for (size_t i = 0; i < cases.size(); ++i) {
        if (i == 1)
            continue;  // (the control: its ratios are the first case's note)
        const Case& c = cases[i];
        Result r = make("pigments", w, h, threads, median(c.times),
                        sim::bytes_per_site_step(c.channels(), !g_reference));
        const auto q = quartiles(c.ratios), noise = quartiles(cases[1].ratios);
        const size_t held = c.palette ? sim::Simulation::bytes_per_site(sims[i].params(), c.channels())
                                      : sim::Simulation::bytes_per_site(c.channels());
        r.note = c.palette ? OIIO::Strutil::fmt::format("  (N = {} of a palette: {:.2f} of C, M, Y's step, quartiles "
                                                         "{:.2f}-{:.2f}; {} B/site held)",
                                                         c.n, q[1], q[0], q[2], held)
                           : OIIO::Strutil::fmt::format("  (C, M, Y, no palette; {} B/site held; a second C, M, Y "
                                                        "shot: {:.2f}, quartiles {:.2f}-{:.2f}: the noise)",
                                                        held, noise[1], noise[0], noise[2]);
        results.push_back(r);
    }
    return results;
}

/// Art direction's cost: the fully wet HD step with three parameters given per site
/// (receptivity and both evaporations, ramps across the frame) against the same step
/// with none, measured in turns so that the machine's drift falls on both.
std::vector<Result> direction_cases(int w, int h, int threads, bool quick)
{
    sim::Simulation sim = wet_simulation(w, h, [](int, int) { return true; });
    const sim::InkParams p = sim.params();
    auto ramp = [&](float lo, float hi) {
        sim::Plane plane(w, h);
        tbb::parallel_for(0, h, [&](int y) {
            for (int x = 0; x < w; ++x)
                plane.at(x, y) = lo + (hi - lo) * float(x) / float(w);
        });
        return plane;
    };
    double plain = 1e30, mapped = 1e30;
    for (int round = 0; round < (quick ? 1 : 3); ++round) {
        sim.direct({});
        plain = std::min(plain, time_per_step([&] { sim.step(); }, 2, quick ? 1 : 3));
        sim::SitePlanes three;
        three.lambda = ramp(0.5f * p.lambda, p.lambda);
        three.epsilon_s = ramp(0.f, 2.f * p.epsilon_s);
        three.epsilon_b = ramp(0.f, 2.f * p.epsilon_b);
        sim.direct(std::move(three));
        mapped = std::min(mapped, time_per_step([&] { sim.step(); }, 2, quick ? 1 : 3));
    }
    const size_t bytes = sim::bytes_per_site_step({}, !g_reference, g_tile_height);
    Result none = make("direction", w, h, threads, plain, bytes);
    none.note = "  (no maps)";
    Result three = make("direction", w, h, threads, mapped, bytes + 3 * sizeof(float));
    three.note = OIIO::Strutil::fmt::format("  (three maps: lambda, epsilonS, epsilonB: {:+.1f} % of the step, "
                                            "+{} B/site)",
                                            100.0 * (mapped / plain - 1.0), 3 * sizeof(float));
    // A paper per object (sim/paper_blend.h): once per frame, the shot's own paper and
    // one object's blended by a coverage (accumulate; follow samples both first).
    sim::State& st = sim.mutable_state();
    st.own_paper = sim::PaperTextures{st.grain, st.alum, st.pinning, st.relief};
    const std::vector<sim::PaperTextures> papers = {*st.own_paper};
    std::vector<sim::PaperLayer> layers(1);
    layers[0] = {0, ramp(0.f, 1.f)};
    const double blend = time_per_step([&] { sim::blend_papers(st, papers, layers); }, 2, quick ? 1 : 3);
    Result paper = make("direction", w, h, threads, blend, (4 + 4 + 1 + 4) * sizeof(float));  // (own, object, coverage -> state)
    paper.note = OIIO::Strutil::fmt::format("  (a paper per object, blended once a frame: {:.1f} ms = {:.2f} fully "
                                            "wet steps)", 1e3 * blend, blend / plain);
    return {none, three, paper};
}

/// A case on a canvas whose state fits in the last-level cache: is the step waiting
/// on memory? (Its "ratio to the triad" is traffic the cache served.)
Result in_cache(Result r)
{
    r.note = OIIO::Strutil::fmt::format("  (in cache: {:.0f} MB of state)",
                                        double(r.width) * r.height * sim::Simulation::bytes_per_site() / 1e6);
    return r;
}

}  // namespace

std::vector<Result> run_cases(int threads, const Options& options, const std::string& inkplay)
{
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    g_reference = options.reference;
    g_tile_height = options.tile_height;
    const bool quick = options.quick;
    auto wanted = [&](const char* name) { return options.only.empty() || options.only == name; };
    std::vector<Result> results;
    const std::vector<std::pair<int, int>> sizes =
        quick ? std::vector<std::pair<int, int>>{{72, 58}, {192, 108}}
              : std::vector<std::pair<int, int>>{{720, 576}, {1920, 1080}, {3840, 2160}};
    if (wanted("full")) {
        for (auto [w, h] : sizes) {
            results.push_back(full_case(w, h, threads, quick));
            if (w == (quick ? 192 : 1920))
                results.back().note += full_against_anchor(quick);
        }
        if (!quick)
            results.push_back(in_cache(full_case(256, 256, threads, quick)));
    }
    const int sw = quick ? 192 : 1920, sh = quick ? 108 : 1080;
    if (wanted("stroke10"))
        results.push_back(stroke_case(sw, sh, threads, quick));
    if (wanted("lbm")) {
        const int lw = quick ? 192 : 3840, lh = quick ? 108 : 2160;
        for (const Result& r : lbm_cases(lw, lh, threads, quick))
            results.push_back(r);
        if (!quick) {
            std::vector<Result> cached = lbm_cases(256, 256, threads, quick);
            const std::string ratio = cached[0].note;
            cached[0] = in_cache(cached[0]);
            cached[0].note += ratio;
            cached[1].note = "  (in cache)";
            results.insert(results.end(), cached.begin(), cached.end());
        }
    }
    if (wanted("paper"))
        for (const Result& r : paper_cases(sw, sh, threads, quick))
            results.push_back(r);
    if (wanted("follow"))
        for (const Result& r : follow_cases(sw, sh, threads, quick))
            results.push_back(r);
    if (wanted("pigments"))
        for (const Result& r : pigment_cases(sw, sh, threads, quick))
            results.push_back(r);
    if (wanted("direction"))
        for (const Result& r : direction_cases(sw, sh, threads, quick))
            results.push_back(r);
    if (!options.reference && (wanted("e2e") || wanted("e2e_nowrite")))  // the CLI runs the fast path only
        for (const Result& r : e2e_cases(sw, sh, threads, inkplay))
            results.push_back(r);
    return results;
}

}  // namespace inkplay::bench
