#include "measure.h"

#include "app/ink_params.h"
#include "config/param_set.h"
#include "sim/paper/paper.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>

#include <tbb/parallel_for.h>

namespace inkplay::bench {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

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

bool g_reference = false;
int g_tile_height = 0;

sim::Simulation wet_simulation(int w, int h, const std::function<bool(int, int)>& inside,
                               const sim::InkParams& params, sim::Channels channels)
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

Result tiled(Result r)
{
    if (g_tile_height > 0)
        r.note += OIIO::Strutil::fmt::format("  (tiles {}x{})", sim::Simulation::kTileWidth, g_tile_height);
    return r;
}

}  // namespace inkplay::bench
