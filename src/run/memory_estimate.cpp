#include "run/memory_estimate.h"

#include <OpenImageIO/strutil.h>

#include <fstream>
#include <unistd.h>

namespace inkplay::app {

double resident_bytes()
{
    std::ifstream statm("/proc/self/statm");
    long pages_total = 0, pages_resident = 0;
    if (!(statm >> pages_total >> pages_resident))
        return 0;
    return double(pages_resident) * double(::sysconf(_SC_PAGESIZE));
}

MemoryEstimate estimate_memory(int width, int height, size_t simulation_bytes_per_site, int output_channels)
{
    const double sites = double(width) * height, f = sizeof(float);
    MemoryEstimate m;
    m.resident = resident_bytes();
    m.simulation = sites * double(simulation_bytes_per_site);
    // Frames in, one at a time: its planes (the first frame's are resident already, and
    // each next frame's read takes their place) and, while it is stamped, the stamp
    // (water + constituents, and its alpha). Files are read a band of rows at a time.
    const double in = sites * f * (6 + 1);
    // Frames out: rendered RGBA and AOV copies, for the frame being written and the
    // one captured and waiting for it; written a band of rows at a time.
    const double out = 2 * sites * f * output_channels;
    m.frame = in + out;
    return m;
}

std::string MemoryEstimate::describe() const
{
    auto mb = [](double b) { return b / (1 << 20); };
    return OIIO::Strutil::fmt::format("memory about {:.0f} MB ({:.0f} MB resident now, {:.0f} MB simulation, "
                                      "{:.0f} MB per-frame buffers)",
                                      mb(total()), mb(resident), mb(simulation), mb(frame));
}

}  // namespace inkplay::app
