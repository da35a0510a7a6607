#pragma once
// A STREAM-style triad measured in the same process as the benchmark, so that
// results are read against this machine's memory bandwidth at this moment.

namespace inkplay::bench {

struct Bandwidth {
    double stream_gbps;  ///< STREAM convention: 12 bytes per float element
    double real_gbps;    ///< real traffic, with the write-allocate of c: 16 bytes
};

/// c = a + s * b over three arrays of `megabytes` each, best of `repetitions`.
Bandwidth measure_triad(int threads, double megabytes = 400, int repetitions = 10);

}  // namespace inkplay::bench
