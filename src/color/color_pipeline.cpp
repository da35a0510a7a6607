#include "color/color_pipeline.h"

#include "common/error.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cstdlib>

namespace OCIO = OCIO_NAMESPACE;

namespace inkplay::color {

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
        sim::Plane& r = *rgb[0];
        OCIO::PlanarImageDesc desc(r.row(0), rgb[1]->row(0), rgb[2]->row(0), nullptr, r.width(), r.height(),
                                   OCIO::BIT_DEPTH_F32, sizeof(float), ptrdiff_t(r.stride() * sizeof(float)));
        cpu->apply(desc);
    } catch (const OCIO::Exception& e) {
        throw Error(ErrorKind::config, "OCIO conversion " + from + " -> " + to + ": " + e.what());
    }
}

}  // namespace inkplay::color
