#pragma once
/// \file traffic.h
/// The memory traffic of one step, counted from the planes each phase reads and
/// writes (docs/performance.md "Counting bytes"): every plane read, every plane written,
/// and one write-allocate for each written plane that is not updated in place.
/// Neighbour reads of rows still in cache count once.

#include "sim/channels.h"

#include <cstddef>
#include <string>
#include <vector>

namespace inkplay::sim {

struct PhaseTraffic {
    std::string phase;
    double read = 0, written = 0, allocated = 0;  ///< bytes per site
    double total() const { return read + written + allocated; }
};

/// The passes of Simulation::step() on a fully wet canvas with evaporation: `fused`,
/// the fast path's (a fused pair reads what the first phase left in cache for free;
/// the last row of each tile, `tile_height` rows, gets its macroscopic update in a
/// pass of its own), else the plain path's seven, one per phase.
std::vector<PhaseTraffic> step_traffic(Channels channels = {}, bool fused = true, int tile_height = 8);
/// Their sum: bytes per site per step (with the scheduler's tiles, or `tile_height` rows).
double bytes_per_site_step(Channels channels = {}, bool fused = true, int tile_height = 0);

}  // namespace inkplay::sim
