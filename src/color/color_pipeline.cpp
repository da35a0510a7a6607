#include "color/color_pipeline.h"

#include "common/error.h"

#include <OpenColorIO/OpenColorIO.h>

#include "sim/parallel.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace OCIO = OCIO_NAMESPACE;

namespace inkplay::color {

namespace {

constexpr int kRowsPerBand = 32;

/// Converts a row giving OCIO each run of equal pixels once. Every OCIO op works on
/// one pixel at a time, so a pixel equal (bit for bit) to the one before it converts
/// to the same value; paper, empty background and flat fills are long runs, and the
/// transfer functions cost a powf per value (most of a frame's I/O time otherwise).
class RowRuns {
public:
    void convert(const OCIO::CPUProcessor& cpu, float* r, float* g, float* b, int width)
    {
        auto same = [](float u, float v) { return std::bit_cast<std::uint32_t>(u) == std::bit_cast<std::uint32_t>(v); };
        m_starts.clear();
        m_pixels.clear();
        for (int x = 0; x < width; ++x)
            if (x == 0 || !same(r[x], r[x - 1]) || !same(g[x], g[x - 1]) || !same(b[x], b[x - 1])) {
                m_starts.push_back(x);
                m_pixels.insert(m_pixels.end(), {r[x], g[x], b[x]});
            }
        const long runs = long(m_starts.size());
        OCIO::PackedImageDesc desc(m_pixels.data(), runs, 1, 3);
        cpu.apply(desc);
        m_starts.push_back(width);
        for (long k = 0; k < runs; ++k)
            for (int x = m_starts[k]; x < m_starts[k + 1]; ++x) {
                r[x] = m_pixels[3 * k];
                g[x] = m_pixels[3 * k + 1];
                b[x] = m_pixels[3 * k + 2];
            }
    }

private:
    std::vector<int> m_starts;    ///< first pixel of each run, then the width
    std::vector<float> m_pixels;  ///< one RGB per run
};

}  // namespace

std::string resolve_config_path(const std::string& explicit_path, const std::string& shipped_path)
{
    if (!explicit_path.empty())
        return explicit_path;
    if (const char* env = std::getenv("OCIO"); env && *env)
        return env;
    return shipped_path;
}

struct ColorPipeline::Impl {
    OCIO::ConstConfigRcPtr config;
};

ColorPipeline::ColorPipeline(const std::string& config_path) : m_impl(new Impl), m_path(config_path)
{
    try {
        m_impl->config = OCIO::Config::CreateFromFile(config_path.c_str());
        m_impl->config->validate();
    } catch (const OCIO::Exception& e) {
        throw Error(ErrorKind::config, "OCIO config " + config_path + ": " + e.what());
    }
    for (const char* role : {"inkplay_working", OCIO::ROLE_COLOR_PICKING, OCIO::ROLE_TEXTURE_PAINT}) {
        if (m_impl->config->hasRole(role)) {
            m_working = m_impl->config->getColorSpace(role)->getName();
            break;
        }
    }
    if (m_working.empty())
        throw Error(ErrorKind::config, "OCIO config " + config_path
                                           + ": defines none of the roles inkplay_working, color_picking, "
                                             "texture_paint (the display-referred space pigments are mixed in)");
}

ColorPipeline::~ColorPipeline() = default;

std::string ColorPipeline::space_for(const std::string& explicit_space, const std::string& file_path) const
{
    const auto& config = m_impl->config;
    if (!explicit_space.empty()) {
        auto cs = config->getColorSpace(explicit_space.c_str());
        if (!cs)
            throw Error(ErrorKind::config, "colour space '" + explicit_space + "' is not in the OCIO config "
                                               + m_path);
        return cs->getName();
    }
    return config->getColorSpaceFromFilepath(file_path.c_str());
}

bool ColorPipeline::is_data(const std::string& space) const
{
    auto cs = m_impl->config->getColorSpace(space.c_str());
    return cs && cs->isData();
}

void ColorPipeline::convert(std::array<sim::Plane*, 3> rgb, const std::string& from, const std::string& to) const
{
    if (from == to || is_data(from) || is_data(to))
        return;
    try {
        auto processor = m_impl->config->getProcessor(from.c_str(), to.c_str());
        if (processor->isNoOp())
            return;
        auto cpu = processor->getDefaultCPUProcessor();
        // Bands of rows on the worker threads (OCIO's apply is thread safe).
        const int width = rgb[0]->width(), height = rgb[0]->height();
        const int bands = (height + kRowsPerBand - 1) / kRowsPerBand;
        sim::parallel_for_index(size_t(bands), [&](size_t band) {
            RowRuns runs;
            const int y0 = int(band) * kRowsPerBand, y1 = std::min(height, y0 + kRowsPerBand);
            for (int y = y0; y < y1; ++y)
                runs.convert(*cpu, rgb[0]->row(y), rgb[1]->row(y), rgb[2]->row(y), width);
        });
    } catch (const OCIO::Exception& e) {
        throw Error(ErrorKind::config, "OCIO conversion " + from + " -> " + to + ": " + e.what());
    }
}

}  // namespace inkplay::color
