#include "cases.h"

#include "follow_cases.h"
#include "lattice_cases.h"
#include "measure.h"

#include "app/ink_params.h"
#include "config/param_set.h"
#include "io/frame_writer.h"
#include "io/half_pixels.h"
#include "sim/pigment/palette_fit.h"
#include "sim/paper/paper.h"
#include "sim/paper/paper_blend.h"
#include "sim/simulation.h"
#include "sim/site_params.h"
#include "sim/step/traffic.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fcntl.h>
#include <functional>
#include <unistd.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

namespace inkplay::bench {

namespace {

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

/// A shot where one object moves over a still plate (issue 36's cost: temporal follow at
/// most twice accumulate at the same stepsPerFrame): an HD sequence of a disc crossing a
/// plate, with its motion vectors, run by the CLI in turns in follow (the carry, the
/// deposit where ink is new) and in accumulate, at 1 and 10 steps a frame, the output off.
Result follow_over_accumulate(int w, int h, int threads, const std::string& inkplay, const std::string& dir)
{
    const int frames = 8;
    const float move = 0.02f * w;  // a frame
    std::vector<float> px(size_t(w) * h * 6);
    for (int n = 1; n <= frames; ++n) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const bool plate = x > w / 10 && x < w - w / 10 && y > h / 7 && y < h - h / 7;
                const double r = std::hypot(x - (0.3 * w + move * n), y - h / 2.0);
                const float a = float(std::clamp(0.1 * h - r + 0.5, 0.0, 1.0));
                float* p = &px[(size_t(y) * w + x) * 6];
                const float under = plate ? 1.f : 0.f;
                p[0] = (0.55f * under) * (1 - a) + 0.2f * a;
                p[1] = (0.6f * under) * (1 - a) + 0.25f * a;
                p[2] = (0.75f * under) * (1 - a) + 0.5f * a;
                p[3] = std::max(under, a);
                p[4] = a > 0.f ? -move : 0.f;  // (to the previous frame)
                p[5] = 0.f;
            }
        OIIO::ImageSpec spec(w, h, 6, OIIO::TypeDesc::HALF);
        spec.channelnames = {"R", "G", "B", "A", "mv.x", "mv.y"};
        auto out = OIIO::ImageOutput::create("exr");
        const std::string name = OIIO::Strutil::fmt::format("{}/plate.{:04d}.exr", dir, n);
        out->open(name, spec);
        out->write_image(OIIO::TypeFloat, px.data());
        out->close();
    }
    std::vector<double> ratios[2];  // follow's time over accumulate's, at 1 and 10 steps a frame
    std::vector<double> follow_steps;  // follow's time a step, at 10 steps a frame
    for (int rep = 0; rep < 3; ++rep)
        for (int s = 0; s < 2; ++s) {
            double t[2];
            for (int follow = 0; follow < 2; ++follow) {
                const std::string cmd = OIIO::Strutil::fmt::format(
                    "'{}' '{}/plate.#.exr' -o '{}/o.#.exr' -q --no-output --threads {} --set stepsPerFrame={} "
                    "--set temporal={} --set motionVectors=custom --set motionLayer=mv --set motionX=x "
                    "--set motionY=y --set motionDirection=backward --set motionYAxis=down",
                    inkplay, dir, dir, threads, s ? 10 : 1, follow ? "follow" : "accumulate");
                const auto t0 = Clock::now();
                if (std::system((cmd + " 2>/dev/null").c_str()) != 0)
                    std::fprintf(stderr, "inkplay-bench: failed: %s\n", cmd.c_str());
                t[follow] = seconds_since(t0);
            }
            ratios[s].push_back(t[1] / t[0]);
            if (s)
                follow_steps.push_back(t[1] / (frames * 10));
        }
    Result r = make("e2e_follow", w, h, threads, median(follow_steps), sim::bytes_per_site_step());
    r.note = OIIO::Strutil::fmt::format(
        "  (an object moving over a still plate, {} frames: follow's time over accumulate's {:.2f} at 1 step a "
        "frame, {:.2f} at 10; at most 2 asked)",
        frames, median(ratios[0]), median(ratios[1]));
    return r;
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
    if (!failed)
        results.push_back(follow_over_accumulate(w, h, threads, inkplay, dir));
    fs::remove_all(dir);
    return results;
}

/// A frame as the CLI writes it (RGBA, half, zip:3): through write_frame_atomic, every
/// write and the fsync checked (io/checked_file_output.h), against OIIO's own file
/// writer of the same bands (buffered stdio) with an fsync and a rename after it, in
/// turns. The difference is what knowing that a frame is whole on the device costs.
std::vector<Result> write_cases(int w, int h, int threads, bool quick)
{
    namespace fs = OIIO::Filesystem;
    const std::string dir = fs::temp_directory_path() + "/inkplay-bench-write-" + std::to_string(::getpid());
    fs::create_directory(dir);
    std::vector<image::Plane> planes;
    for (int c = 0; c < 4; ++c) {
        image::Plane& p = planes.emplace_back(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)  // (a stain's worth of variation, for the deflate)
                p.at(x, y) = float(0.5 + 0.4 * std::sin(0.05 * x + 0.3 * c) * std::cos(0.07 * y));
    }
    std::vector<io::OutputChannel> channels;
    for (int c = 0; c < 4; ++c)
        channels.push_back({std::string(1, "RGBA"[c]), &planes[c]});
    io::WriteOptions options;
    options.compression = io::resolve_compression("auto", "f.exr");
    options.data_type = "half";
    std::vector<float> interleaved(size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
                interleaved[(size_t(y) * w + x) * 4 + c] = planes[c].at(x, y);
    std::vector<std::uint16_t> halves(interleaved.size());  // (converted as the frame writer does)
    io::floats_to_halves(interleaved.data(), halves.data(), halves.size());
    const std::string checked = dir + "/checked.exr", library = dir + "/library.exr";
    const InTurns turns = in_turns(
        {[&] { io::write_frame_atomic(checked, channels, options); },
         [&] {
             OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::HALF);
             spec.attribute("compression", options.compression);
             auto out = OIIO::ImageOutput::create(library);
             const std::string tmp = library + ".tmp";
             out->open(tmp, spec);
             out->write_image(OIIO::TypeHalf, halves.data());
             out->close();
             const int fd = ::open(tmp.c_str(), O_RDONLY);
             ::fsync(fd);
             ::close(fd);
             std::rename(tmp.c_str(), library.c_str());
             io::sync_directory(library);
         }},
        quick ? 2 : 6, quick ? 1 : 3);
    fs::remove_all(dir);
    std::vector<Result> results;
    const char* what[] = {"checked writes", "OIIO's file writer"};
    for (int i = 0; i < 2; ++i) {
        Result r = make("write", w, h, threads, median(turns.times[i]), 0);
        r.note = OIIO::Strutil::fmt::format("  ({:.1f} ms a frame, {}; {:.2f}x the checked)", 1e3 * median(turns.times[i]),
                                            what[i], median(turns.ratios[i]));
        results.push_back(r);
    }
    return results;
}

/// The generated paper of each preset at w x h (sim/paper/paper.h), once per shot: its time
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
    // A paper per object (sim/paper/paper_blend.h): once per frame, the shot's own paper and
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
    if (wanted("write"))
        for (const Result& r : write_cases(sw, sh, threads, quick))
            results.push_back(r);
    if (!options.reference && (wanted("e2e") || wanted("e2e_nowrite")))  // the CLI runs the fast path only
        for (const Result& r : e2e_cases(sw, sh, threads, inkplay))
            results.push_back(r);
    return results;
}

}  // namespace inkplay::bench
