/// inkplay-bench: speed of the ink step against this machine's memory bandwidth.
/// Prints, per case: grid, threads, MLUPS of the whole step, bytes/site/step from the
/// layout's own accounting (sim/step/traffic.h), achieved GB/s, and its ratio to a STREAM
/// triad measured first in the same process. Medians over repetitions.
///
///   inkplay-bench            a table
///   inkplay-bench --json     the same as a JSON array
///   inkplay-bench --quick    small grids, few repetitions (a smoke test)
///   inkplay-bench --reference   the plain phases, to see what the fast kernels gain
///   inkplay-bench --only CASE   one case (full, stroke10, lbm (with the anchor), paper, follow, pigments,
///                               direction, e2e)
///   inkplay-bench --tile-height N   the full and stroke10 cases on tiles N rows high
///                                   (the traffic counted for them), to see what
///                                   the tile rows' extra passes cost

#include "run/cpu_affinity.h"
#include "cases.h"
#include "image/plane.h"
#include "stream_triad.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace inkplay::bench;

int main(int argc, char** argv)
{
    // As the CLI: an OpenMP binding in the environment must not time one core as two.
    const inkplay::app::CpuAffinity affinity = inkplay::app::restore_cpu_affinity();
    inkplay::image::keep_freed_planes(size_t(8) << 30);  // as the CLI: a frame's planes reuse the last one's memory
    bool json = false;
    Options options;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--json"))
            json = true;
        else if (!std::strcmp(argv[i], "--quick"))
            options.quick = true;
        else if (!std::strcmp(argv[i], "--reference"))
            options.reference = true;
        else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
            options.only = argv[++i];
        else if (!std::strcmp(argv[i], "--tile-height") && i + 1 < argc && std::atoi(argv[i + 1]) > 0)
            options.tile_height = std::atoi(argv[++i]);
        else {
            std::fprintf(stderr,
                         "usage: inkplay-bench [--json] [--quick] [--reference] [--only CASE] [--tile-height N]\n");
            return 64;
        }
    }
    const bool quick = options.quick;
    std::fprintf(stderr, "inkplay-bench: cpus %s%s%s\n", inkplay::app::cpu_list(affinity.cpus).c_str(),
                 affinity.note.empty() ? "" : ", ", affinity.note.c_str());
    const std::string inkplay = std::string(argv[0]).substr(0, std::string(argv[0]).rfind('/') + 1) + "inkplay";
    std::vector<Result> results;
    for (int threads : {1, 2}) {
        const Bandwidth bw = measure_triad(threads, quick ? 40 : 400, quick ? 3 : 10);
        for (Result r : run_cases(threads, options, inkplay)) {
            r.stream_gbps = bw.real_gbps;
            results.push_back(r);
            if (!json)
                std::printf("%-12s %5dx%-5d threads %d  %8.1f MLUPS  %6.0f B/site  %6.1f GB/s  %4.2f of triad "
                            "(%5.1f GB/s real, %5.1f STREAM)%s\n",
                            r.name.c_str(), r.width, r.height, r.threads, r.mlups, r.bytes_per_site, r.gbps,
                            r.gbps / bw.real_gbps, bw.real_gbps, bw.stream_gbps, r.note.c_str());
        }
    }
    if (json) {
        std::printf("[\n");
        for (size_t i = 0; i < results.size(); ++i) {
            const Result& r = results[i];
            std::printf("  {\"case\": \"%s\", \"width\": %d, \"height\": %d, \"threads\": %d, \"mlups\": %.3f, "
                        "\"bytes_per_site\": %.1f, \"gbps\": %.3f, \"stream_gbps\": %.3f}%s\n",
                        r.name.c_str(), r.width, r.height, r.threads, r.mlups, r.bytes_per_site, r.gbps,
                        r.stream_gbps, i + 1 < results.size() ? "," : "");
        }
        std::printf("]\n");
    }
    return 0;
}
