#include "stream_triad.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace inkplay::bench {

Bandwidth measure_triad(int threads, double megabytes, int repetitions)
{
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const size_t n = size_t(megabytes * 1e6 / sizeof(float));
    auto alloc = [n] { return std::unique_ptr<float[]>(new float[n]); };
    auto a = alloc(), b = alloc(), c = alloc();
    tbb::static_partitioner part;
    auto over = [&](auto&& body) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i)
                body(i);
        }, part);
    };
    over([&](size_t i) { a[i] = 1.f; b[i] = 2.f; c[i] = 0.f; });  // first touch by the same threads
    double best = 1e30;
    for (int rep = 0; rep < repetitions; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        over([&](size_t i) { c[i] = a[i] + 3.f * b[i]; });
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::min(best, s);
    }
    volatile float sink = c[n / 2];
    (void)sink;
    return {12.0 * n / best / 1e9, 16.0 * n / best / 1e9};
}

}  // namespace inkplay::bench
