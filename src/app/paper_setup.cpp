#include "app/paper_setup.h"

#include "io/textures.h"
#include "sim/paper.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/strutil.h>

namespace inkplay::app {

namespace {
std::string texture_path(const config::ParamSet& params, const std::string& name, const std::string& output_dir)
{
    const std::string origin = params.origin(name);
    if (origin != "default" && origin != "--set")
        return params.path(name);  // written in the config file: relative to it
    const std::string p = params.text(name);
    if (p.empty() || output_dir.empty() || OIIO::Filesystem::path_is_absolute(p))
        return p;
    return output_dir + "/" + p;
}
}  // namespace

Paper setup_paper(const config::ParamSet& params, int width, int height, const std::string& output_dir,
                  bool save_generated)
{
    using OIIO::Strutil::fmt::format;
    Paper paper;
    paper.grain = io::load_grain(texture_path(params, "grainTexture", output_dir), width, height, paper.warnings);
    const auto seed = (std::uint64_t)params.integer("seed");
    const float alum_density = float(params.real("alumDensity"));
    const float pin_density = float(params.real("pinningDensity"));
    const float pin_length = float(params.real("pinningLength"));
    if (!save_generated) {
        paper.alum = sim::generate_alum(width, height, seed, alum_density);
        paper.pinning = sim::generate_pinning(width, height, seed, pin_density, pin_length);
        return paper;
    }
    paper.alum = io::load_or_generate(
        texture_path(params, "alumTexture", output_dir), width, height,
        format("alum seed={} density={:g}", seed, alum_density),
        [&] { return sim::generate_alum(width, height, seed, alum_density); }, paper.warnings, paper.notes);
    paper.pinning = io::load_or_generate(
        texture_path(params, "pinningTexture", output_dir), width, height,
        format("pinning seed={} density={:g} length={:g}", seed, pin_density, pin_length),
        [&] { return sim::generate_pinning(width, height, seed, pin_density, pin_length); }, paper.warnings,
        paper.notes);
    return paper;
}

}  // namespace inkplay::app
