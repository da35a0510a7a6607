#include "app/paper_setup.h"

#include "app/ink_params.h"
#include "common/error.h"
#include "config/presets.h"
#include "io/textures.h"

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

/// The recipe as a line: what a saved texture records, so that another paper or
/// another canvas never reuses it silently.
std::string recipe_line(const config::ParamSet& params, int width, int height)
{
    std::string line = OIIO::Strutil::fmt::format("{}x{} paper={} seed={}", width, height, params.text("paper"),
                                                  params.integer("seed"));
    for (const char* key : {"paperDpi", "fibreDensity", "fibreLength", "fibreLengthSpread", "fibreWidth",
                            "fibreCurl", "fibreAlignment", "fibreDirection", "flocSize", "flocStrength", "finesDensity",
                            "finesLength", "alumDensity", "alumSize", "feltSize", "feltStrength"})
        line += OIIO::Strutil::fmt::format(" {}={}", key, params.written(key));
    return line;
}

sim::PaperTextures blank_paper(int width, int height)
{
    // The thesis' fallback (4.4.3): white grain, no alum, no pinning lines, flat.
    sim::PaperTextures paper{image::Plane(width, height), image::Plane(width, height), image::Plane(width, height),
                             image::Plane(width, height)};
    paper.grain.fill(1.f);
    return paper;
}

}  // namespace

Paper setup_paper(const config::ParamSet& params, int width, int height, const std::string& output_dir,
                  bool save_generated, bool strict)
{
    using OIIO::Strutil::fmt::format;
    Paper paper;
    const std::string preset = params.text("paper");
    const auto seed = (std::uint64_t)params.integer("seed");
    const sim::PaperRecipe recipe = paper_recipe(params);
    if (preset == "blank") {
        paper.textures = blank_paper(width, height);
        paper.description = "blank (uniform)";
    } else {
        paper.textures = sim::generate_paper(width, height, seed, recipe);
        paper.description = format("generated {} (seed {}, {:g} dpi)", preset, seed, recipe.dpi);
    }
    const std::string grain = texture_path(params, "grainTexture", output_dir);
    if (!grain.empty()) {
        if (strict && !OIIO::Filesystem::exists(grain))
            throw Error(ErrorKind::input_missing, grain + ": the grainTexture is missing; a farm run does not fall back "
                                                          "to blank paper (fix the path, or unset grainTexture for "
                                                          "the generated paper)");
        paper.textures.grain = io::load_grain(grain, width, height, paper.warnings);
        paper.description += ", grain from " + grain;
    }
    if (!save_generated)
        return paper;
    const std::string recipe_text = recipe_line(params, width, height);
    auto saved = [&](const char* key, image::Plane& texture) {
        const std::string path = texture_path(params, key, output_dir);
        if (!path.empty())
            texture = io::load_or_generate(path, width, height, recipe_text, [&] { return texture; }, paper.warnings,
                                           paper.notes);
    };
    saved("alumTexture", paper.textures.alum);
    saved("pinningTexture", paper.textures.pinning);
    return paper;
}

sim::PaperTextures object_paper(const config::ParamSet& params, const std::string& paper, int width, int height)
{
    if (paper == "blank")
        return blank_paper(width, height);
    const config::ParamSet on_paper = config::with_paper(params, paper);
    return sim::generate_paper(width, height, (std::uint64_t)on_paper.integer("seed"), paper_recipe(on_paper));
}

}  // namespace inkplay::app
