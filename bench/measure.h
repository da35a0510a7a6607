#pragma once
// What every case of inkplay-bench shares: its clock, medians and quartiles, steps timed
// in turns, the bench's ink parameters and fully wet simulations, and a Result from a
// step's time.

#include "cases.h"

#include "sim/simulation.h"

#include <array>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace inkplay::bench {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0);
double median(std::vector<double> v);
/// The lower quartile, the median and the upper quartile.
std::array<double, 3> quartiles(std::vector<double> v);

/// Median seconds per call of `step` over `reps` repetitions of `per_rep` calls.
double time_per_step(const std::function<void()>& step, int reps, int per_rep);

/// Steps timed in turns, `per_round` calls of each a round (a first round a warm-up):
/// each one's seconds per call, round by round, and its ratio to the first step's in
/// the same round (the machine's drift falls on all of them alike).
struct InTurns {
    std::vector<std::vector<double>> times, ratios;
};
InTurns in_turns(const std::vector<std::function<void()>>& steps, int rounds, int per_round);

extern bool g_reference;   ///< --reference: the plain phases instead of the fast kernels
extern int g_tile_height;  ///< --tile-height: the full and stroke10 cases' tiles (0: the scheduler's)

/// The default ink, evaporating slowly enough to stay wet for a measurement, flowing.
sim::InkParams bench_params();
/// Water everywhere `inside(x, y)` says, on textured paper, flowing (three steps in).
sim::Simulation wet_simulation(int w, int h, const std::function<bool(int, int)>& inside,
                               const sim::InkParams& params = bench_params(), sim::Channels channels = {});

/// A case's result from its time a step and the bytes a site it moves.
Result make(const std::string& name, int w, int h, int threads, double step_seconds, double bytes);
/// The note of a case run with other tiles than the scheduler's.
Result tiled(Result r);

}  // namespace inkplay::bench
