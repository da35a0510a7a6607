#include "color/color_pipeline.h"

#include "common/error.h"

#include <OpenColorIO/OpenColorIO.h>

#include "sim/parallel.h"

#include <algorithm>
#include <cstdlib>

namespace OCIO = OCIO_NAMESPACE;

namespace inkplay::color {

namespace {
constexpr int kRowsPerBand = 32;
}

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
        // Bands of rows on the worker threads: every OCIO op is per pixel, so the
        // bands give the same values as one call (OCIO's apply is thread safe); the
        // transfer functions cost a powf per value, a frame's largest I/O cost.
        const int width = rgb[0]->width(), height = rgb[0]->height();
        const int bands = (height + kRowsPerBand - 1) / kRowsPerBand;
        const ptrdiff_t stride = ptrdiff_t(rgb[0]->stride() * sizeof(float));
        sim::parallel_for_index(size_t(bands), [&](size_t band) {
            const int y0 = int(band) * kRowsPerBand, rows = std::min(kRowsPerBand, height - y0);
            OCIO::PlanarImageDesc desc(rgb[0]->row(y0), rgb[1]->row(y0), rgb[2]->row(y0), nullptr, width, rows,
                                       OCIO::BIT_DEPTH_F32, sizeof(float), stride);
            cpu->apply(desc);
        });
    } catch (const OCIO::Exception& e) {
        throw Error(ErrorKind::config, "OCIO conversion " + from + " -> " + to + ": " + e.what());
    }
}

}  // namespace inkplay::color
