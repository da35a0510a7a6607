#pragma once
/// \file memory_estimate.h
/// The RAM a run needs (thesis 4.2.3), from the layout the code allocates: what the
/// process holds already (libraries, the first frame), the simulation's planes, and
/// the buffers one frame passes through on its way in and out.

#include <cstddef>
#include <string>

namespace inkplay::app {

struct MemoryEstimate {
    double resident = 0;    ///< bytes held now (/proc/self/statm)
    double simulation = 0;  ///< Simulation::bytes_per_site() per site
    double frame = 0;       ///< per-frame buffers: read, stamp, render, write
    double total() const { return resident + simulation + frame; }
    std::string describe() const;
};

/// `simulation_bytes_per_site` from Simulation::bytes_per_site(), `output_channels`
/// written (RGBA + AOVs). Call it with the first frame read: its planes are counted in
/// what is resident.
MemoryEstimate estimate_memory(int width, int height, size_t simulation_bytes_per_site, int output_channels);

/// Bytes resident now, 0 where /proc is not there.
double resident_bytes();

}  // namespace inkplay::app
