#pragma once
// The benchmark cases: what each measures is in docs/performance.md.

#include <string>
#include <vector>

namespace inkplay::bench {

struct Result {
    std::string name;  ///< full, stroke10, lbm, anchor, paper, follow, pigments, direction, write, e2e, e2e_nowrite
    int width = 0, height = 0, threads = 0;
    double mlups = 0;           ///< million site updates per second (median)
    double bytes_per_site = 0;  ///< per step, from sim/step/traffic.h
    double gbps = 0;            ///< mlups * bytes_per_site
    double stream_gbps = 0;     ///< the in-process triad, real traffic
    std::string note;
};

struct Options {
    bool quick = false;      ///< small grids, few repetitions
    bool reference = false;  ///< the plain phases instead of the fast kernels (no e2e cases)
    std::string only;        ///< one case, or all when empty
    int tile_height = 0;     ///< the full and stroke10 cases' tile height (0: the scheduler's)
};

/// The cases at `threads` threads; `inkplay` is the CLI for the end-to-end cases.
std::vector<Result> run_cases(int threads, const Options& options, const std::string& inkplay);

}  // namespace inkplay::bench
