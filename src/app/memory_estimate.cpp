#include "app/memory_estimate.h"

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

MemoryEstimate estimate_memory(int width, int height, size_t simulation_bytes_per_site, int input_channels,
                               int output_channels, int output_bytes_per_channel)
{
    const double sites = double(width) * height, f = sizeof(float);
    MemoryEstimate m;
    m.resident = resident_bytes();
    m.simulation = sites * double(simulation_bytes_per_site);
    // One frame in: the decoded pixels (and their display-window copy), the planes
    // taken from them, the stamp (water + constituents) and its alpha.
    const double in = sites * f * (2.0 * input_channels + input_channels + 6 + 1);
    // One frame out: rendered RGBA, the interleaved float buffer, the file's pixel
    // type, and the same again inside the EXR/TIFF writer.
    // Two frames are out at once: one written on the writer thread, one captured
    // (rendered RGBA and AOV copies) waiting for it.
    const double out = sites * (4 * f + output_channels * (f + 2.0 * output_bytes_per_channel))
                       + sites * output_channels * f;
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
