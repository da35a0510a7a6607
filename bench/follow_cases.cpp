#include "follow_cases.h"

#include "measure.h"

#include "io/checkpoint.h"
#include "motion/vectors.h"
#include "sim/follow/carry.h"
#include "sim/follow/lag.h"
#include "sim/follow/warp.h"
#include "sim/simulation.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <tbb/parallel_for.h>

namespace inkplay::bench {

namespace {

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

/// A camera's pan of `shift` sites a frame to the right over still content: every
/// pixel's vectors alike (the carry moves the state by whole sites, sim/follow/lag.h).
sim::FrameVectors panning_vectors(int w, int h, float shift)
{
    sim::FrameVectors v;
    v.primary = {sim::Plane(w, h), sim::Plane(w, h)};
    v.reverse = sim::Field{sim::Plane(w, h), sim::Plane(w, h)};
    v.primary.dx.fill(-shift);
    v.reverse->dx.fill(shift);
    return v;
}

/// The planes of `st` whose values `carry` changes: what a carry writes (the carry's
/// vectors, handed over as the state's record of the motion, are moved in, not
/// written: left out by their buffers). Found by hashing every plane before and after,
/// on a copy.
std::vector<const sim::Plane*> planes_a_carry_writes(const sim::State& st, sim::Carry carry)
{
    auto hashes = [](const sim::State& s) {
        std::vector<unsigned long long> out;
        sim::for_each_plane(s, [&](const std::string&, const sim::Plane& p) { out.push_back(io::plane_hash(p, 1)); });
        return out;
    };
    const float* handed_over[] = {carry.dx.row(0), carry.dy.row(0)};
    sim::State carried = st;
    sim::carry_state(carried, std::move(carry), sim::CarryRules{});
    const std::vector<unsigned long long> before = hashes(st), after = hashes(carried);
    std::vector<const float*> moved_in;
    sim::for_each_plane(carried, [&](const std::string&, const sim::Plane& p) { moved_in.push_back(p.row(0)); });
    std::vector<const sim::Plane*> planes;
    size_t i = 0;
    sim::for_each_plane(st, [&](const std::string&, const sim::Plane& p) {
        const bool handed = moved_in[i] == handed_over[0] || moved_in[i] == handed_over[1];
        if (!handed && before[i] != after[i])
            planes.push_back(&p);
        ++i;
    });
    return planes;
}

/// The arithmetic of a carry's warps with their planes in the cache: `planes` planes
/// warped as plain planes (a carry warps its pigments as amounts, which cost more) by
/// kRows rows from the middle of the vectors `v` (the turning camera and the disc's rim),
/// small enough that their sources and results stay in the last-level cache. A site
/// that would read outside the band, or its last row or column, reads inside them
/// instead (every site reads its pair of taps, as a frame's inner sites do). What a
/// carry folded into the step's kernels would still compute: the bound a fold has to
/// beat (docs/performance.md, "Moving shots").
class WarpsInCache {
  public:
    static constexpr int kRows = 32; ///< the band's rows
    WarpsInCache(const sim::FrameVectors& v, size_t planes) : m_sampler(band(v.primary.dx, v.primary.dy))
    {
        for (size_t i = 0; i < planes; ++i) {
            m_sources.emplace_back(m_sampler.width(), kRows);
            m_sources.back().fill(0.25f + 0.01f * float(i));
            m_results.emplace_back(m_sampler.width(), kRows);
        }
        for (size_t i = 0; i < planes; ++i)
            m_jobs.push_back({&m_sources[i], &m_results[i]});
    }
    WarpsInCache(const WarpsInCache&) = delete;
    WarpsInCache& operator=(const WarpsInCache&) = delete;

    /// The warps done `times` over: seconds a site, each time.
    double seconds_a_site(int times) const
    {
        const auto t0 = Clock::now();
        for (int i = 0; i < times; ++i)
            sim::warp(m_jobs, m_sampler);
        return seconds_since(t0) / times / (double(m_sampler.width()) * kRows);
    }

  private:
    static sim::Sampler band(const sim::Plane& vx, const sim::Plane& vy)
    {
        const int w = vx.width(), y0 = vx.height() / 2 - kRows / 2;
        sim::Plane dx(w, kRows), dy(w, kRows);
        for (int y = 0; y < kRows; ++y)
            for (int x = 0; x < w; ++x) {
                dx.at(x, y) = std::clamp(float(x) + vx.at(x, y0 + y), 0.f, float(w - 2)) - float(x);
                dy.at(x, y) = std::clamp(float(y) + vy.at(x, y0 + y), 0.f, float(kRows - 2)) - float(y);
            }
        return sim::Sampler(dx, dy, sim::MaskPlane());
    }
    sim::Sampler m_sampler;
    std::vector<sim::Plane> m_sources, m_results;
    std::vector<sim::WarpJob> m_jobs;
};

}  // namespace

/// Temporal follow's transport between two frames of an HD shot: the carry computed from
/// both frames' vectors (motion/vectors.h), the state and the paper carried
/// (sim/follow/carry.h), in fully wet steps measured here; for a fully wet state (the worst
/// case) and one wet over a tenth of the frame (stroke10's ellipse: the rows its water
/// does not reach carry only the ink, the fixture and the paper); and two bounds, a
/// plain copy of the planes a carry writes and their warps in the cache.
std::vector<Result> follow_cases(int w, int h, int threads, bool quick)
{
    sim::Simulation sim = wet_simulation(w, h, [](int, int) { return true; });
    const double a = w * 0.3, b = h * 0.1 / (0.3 * M_PI);
    sim::Simulation stroke = wet_simulation(w, h, [&](int x, int y) {
        const double dx = (x - w / 2.0) / a, dy = (y - h / 2.0) / b;
        return dx * dx + dy * dy <= 1.0;
    });
    sim::Simulation panned = wet_simulation(w, h, [](int, int) { return true; });
    sim.mutable_state().carry_along();
    stroke.mutable_state().carry_along();
    panned.mutable_state().carry_along();
    const sim::FrameVectors before = moving_vectors(w, h, w * 0.4), now = moving_vectors(w, h, w * 0.4 + 12);
    const sim::FrameVectors pan = panning_vectors(w, h, 0.37f);
    // What a pan adds where the lag is kept: the frame deposited sampled at the sites
    // (water, 5 constituents, velocity, alpha) and the frame written sampled back (RGBA).
    std::vector<sim::Plane> lagged(13, sim::Plane(w, h));
    std::vector<sim::Plane*> lagged_planes;
    for (sim::Plane& p : lagged)
        lagged_planes.push_back(&p);
    // In rounds, as the CLI runs them: a fully wet step, the carry found, then handed to
    // the state (its vectors become the state's record of the motion); a copy of it,
    // untimed, carries the stroke. Each part is stated as the median of its ratios to
    // the step of its own round (the VM's drift falls on both) and its median time.
    // The least any transport pass that writes its result can take: a plain copy of the
    // planes the carry writes (docs/performance.md, "Moving shots": the one-step
    // target against it).
    const std::vector<const sim::Plane*> written =
        planes_a_carry_writes(sim.state(), *motion::carry_between(&before, now, 1.f));
    std::vector<sim::Plane> copies;
    for (const sim::Plane* p : written)
        copies.emplace_back(p->width(), p->height(), sim::Plane::Uninitialized{});
    const WarpsInCache cached_warps(now, written.size());
    std::vector<double> steps, finds, transports, partlies, plain_copies, cached_warps_a_site, pans, samplings;
    std::vector<double> find_steps, transport_steps, both_steps, partly_steps, partly_both_steps, copy_steps,
        cached_warp_steps, pan_steps, sampling_steps;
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
        t0 = Clock::now();
        sim::carry_state(panned.mutable_state(), std::move(*motion::carry_between(&pan, pan, 1.f)), sim::CarryRules{});
        const double pan_carry = seconds_since(t0);
        t0 = Clock::now();
        sim::screen_to_sites(*panned.state().carried, lagged_planes);
        const double sampling = seconds_since(t0);
        t0 = Clock::now();
        tbb::parallel_for(0, h, [&](int y) {
            for (size_t i = 0; i < written.size(); ++i)
                std::copy(written[i]->row(y), written[i]->row(y) + w, copies[i].row(y));
        });
        const double copy_time = seconds_since(t0);
        const double cached_warp = cached_warps.seconds_a_site(quick ? 2 : 20);
        if (r == 0)
            continue;
        plain_copies.push_back(copy_time), copy_steps.push_back(copy_time / step);
        cached_warps_a_site.push_back(cached_warp), cached_warp_steps.push_back(cached_warp * w * h / step);
        steps.push_back(step), finds.push_back(find), transports.push_back(transport), partlies.push_back(partly);
        find_steps.push_back(find / step), transport_steps.push_back(transport / step);
        both_steps.push_back((find + transport) / step), partly_steps.push_back(partly / step);
        partly_both_steps.push_back((find + partly) / step);
        pans.push_back(pan_carry), pan_steps.push_back(pan_carry / step);
        samplings.push_back(sampling), sampling_steps.push_back(sampling / step);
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
                 {"both, wet over a tenth", find + partly, median(partly_both_steps)},
                 {"a pan of 0.37 px: vectors to carry and the carry by whole sites", median(pans), median(pan_steps)},
                 {"a pan's lag: the 13 planes of a frame deposited and written, sampled", median(samplings),
                  median(sampling_steps)}};
    for (const auto& part : parts) {
        Result r = make("follow", w, h, threads, part.t, 0);
        r.note = OIIO::Strutil::fmt::format("  ({}: {:.1f} ms = {:.2f} fully wet steps; the step {:.1f} ms)", part.what,
                                            1e3 * part.t, part.steps, 1e3 * median(steps));
        results.push_back(r);
    }
    Result floor = make("follow", w, h, threads, median(plain_copies), 0);
    floor.note = OIIO::Strutil::fmt::format(
        "  (a plain copy of the {} planes the carry changes: {:.1f} ms = {:.2f} fully wet steps, about the least a "
        "transport pass can take)",
        written.size(), 1e3 * median(plain_copies), median(copy_steps));
    results.push_back(floor);
    const double cached_warp = median(cached_warps_a_site);
    Result cached = make("follow", w, h, threads, cached_warp * w * h, 0);
    cached.note = OIIO::Strutil::fmt::format(
        "  (the warps of {} plain planes in the cache, {} rows: {:.2f} ns a site = {:.2f} fully wet steps, the least a "
        "carry folded into the step would add)",
        written.size(), WarpsInCache::kRows, 1e9 * cached_warp, median(cached_warp_steps));
    results.push_back(cached);
    return results;
}

}  // namespace inkplay::bench
