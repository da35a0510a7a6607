#include "app/ink_params.h"

#include "common/error.h"
#include "sim/pigment/palette_fit.h"

#include <OpenImageIO/strutil.h>

namespace inkplay::app {

sim::InkParams ink_params(const config::ParamSet& ps)
{
    auto r = [&](const char* name) { return float(ps.real(name)); };
    sim::InkParams p;
    p.omega = r("omega");
    p.rho0 = r("rho0");
    p.alpha = r("alpha");
    p.speed_scale = r("speedScale");
    p.pi = r("pi");
    p.lambda = r("lambda");
    p.base_mask = r("baseMask");
    const auto v = ps.reals("initialVelocity");
    p.initial_velocity[0] = float(v[0]);
    p.initial_velocity[1] = float(v[1]);
    const char* k[] = {"k1", "k2", "k3", "k4", "k5"};
    for (int i = 0; i < 5; ++i)
        p.k[i] = r(k[i]);
    p.pinning_kappa = r("pinningKappa");
    p.q[0] = r("q1");
    p.q[1] = r("q2");
    p.q[2] = r("q3");
    p.theta = r("theta");
    p.epsilon_s = r("epsilonS");
    p.epsilon_b = r("epsilonB");
    p.edge_band = r("edgeBand");
    p.epsilon_relief = r("epsilonRelief");
    p.pf_back_distribution = r("pfBackDistribution");
    p.gamma = r("gamma");
    p.pigment_diffusion = r("pigmentDiffusion");
    p.varsigma = r("varsigma");
    p.eta = r("eta");
    p.fibre_fixture = r("fibreFixture");
    p.mu = r("mu");
    p.xi = r("xi");
    p.boundary_trimming = ps.boolean("boundaryTrimming");
    p.trim_scale = r("trimScale");
    p.trim_bias = r("trimBias");
    p.palette = palette(ps);
    // Granulating pigments show the paper's height by settling in its valleys
    // (docs/pigments.md); the relief's uneven drying, which draws ink to the peaks,
    // would undo it: off for a palette with such a pigment unless set (the default
    // dyes keep it, and with it the thesis ink's look).
    if (p.palette && ps.origin("epsilonRelief") == "default")
        for (const sim::Pigment& pigment : p.palette->pigments)
            if (pigment.granularity > 0.f)
                p.epsilon_relief = 0.f;
    p.pigment_rate = r("pigmentRate");
    p.lift_share = r("liftShare");
    return p;
}

std::vector<sim::Pigment> own_pigments(const config::ParamSet& ps)
{
    const std::vector<std::string>& fields = ps.values("pigment");
    std::vector<sim::Pigment> own;
    for (size_t first = 0; first + 10 <= fields.size(); first += 10) {
        auto number = [&](size_t i) { return float(OIIO::Strutil::stof(fields[first + i])); };
        sim::Pigment p{sim::pigment_key(fields[first]),
                       {number(1), number(2), number(3)},
                       {number(4), number(5), number(6)},
                       number(7),
                       number(8),
                       number(9)};
        if (const std::string problem = sim::pigment_problem(p); !problem.empty())
            throw Error(ErrorKind::config, ps.origin("pigment") + ": pigment " + fields[first] + ": " + problem);
        for (const sim::Pigment& already : own)
            if (already.name == p.name)
                throw Error(ErrorKind::config, ps.origin("pigment") + ": pigment " + p.name + " is defined twice");
        own.push_back(std::move(p));
    }
    return own;
}

std::shared_ptr<const sim::Palette> palette(const config::ParamSet& ps)
{
    const std::string names = ps.text("pigments");
    const OIIO::string_view stripped = OIIO::Strutil::strip(names);
    if (stripped.empty() || OIIO::Strutil::iequals(stripped, "none"))
        return nullptr;  // the thesis' ink
    auto palette = std::make_shared<sim::Palette>();
    const std::vector<sim::Pigment> own = own_pigments(ps);
    const std::string where = ps.origin("pigments") + ": pigments: ";
    for (const std::string& name : OIIO::Strutil::splits(names, ",")) {
        const std::string key = sim::pigment_key(OIIO::Strutil::strip(name));
        const sim::Pigment* pigment = sim::find_pigment(key, own);
        if (!pigment) {
            std::string known;
            for (const auto* list : {&own, &sim::published_pigments()})
                for (const sim::Pigment& p : *list)
                    known += (known.empty() ? "" : ", ") + p.name;
            throw Error(ErrorKind::config, where + "no pigment '" + std::string(OIIO::Strutil::strip(name)) + "' (known: " + known + ")");
        }
        for (const sim::Pigment& already : palette->pigments)
            if (already.name == pigment->name)
                throw Error(ErrorKind::config, where + pigment->name + " is named twice");
        palette->pigments.push_back(*pigment);
    }
    if (palette->pigments.size() > size_t(sim::Palette::kMaxPigments))
        throw Error(ErrorKind::config, where + OIIO::Strutil::fmt::format("{} pigments; a palette holds at most {}",
                                                                         palette->pigments.size(), sim::Palette::kMaxPigments));
    const std::vector<double> paper = ps.reals("paperColour");
    for (int c = 0; c < 3; ++c)
        palette->paper[size_t(c)] = float(paper[size_t(c)]);
    return palette;
}

sim::PaperRecipe paper_recipe(const config::ParamSet& ps)
{
    auto r = [&](const char* name) { return float(ps.real(name)); };
    sim::PaperRecipe recipe;
    recipe.dpi = r("paperDpi");
    recipe.fibre_density = r("fibreDensity");
    recipe.fibre_length = r("fibreLength");
    recipe.fibre_length_spread = r("fibreLengthSpread");
    recipe.fibre_width = r("fibreWidth");
    recipe.fibre_curl = r("fibreCurl");
    recipe.fibre_alignment = r("fibreAlignment");
    recipe.machine_direction = r("fibreDirection");
    recipe.floc_size = r("flocSize");
    recipe.floc_strength = r("flocStrength");
    recipe.fines_density = r("finesDensity");
    recipe.fines_length = r("finesLength");
    recipe.alum_density = r("alumDensity");
    recipe.alum_size = r("alumSize");
    recipe.felt_size = r("feltSize");
    recipe.felt_strength = r("feltStrength");
    return recipe;
}

sim::StampRules stamp_rules(const config::ParamSet& ps)
{
    sim::StampRules rules;
    rules.alpha_from_image = ps.boolean("alphaFromImage");
    if (ps.has("maskingColourRGB")) {
        const auto m = ps.reals("maskingColourRGB");
        rules.masking_colour = std::array<int, 3>{int(m[0]), int(m[1]), int(m[2])};
    }
    rules.invert_alpha = ps.boolean("invertAlpha");
    rules.water_amount = float(ps.real("waterAmount"));
    rules.glue_amount = float(ps.real("glueAmount"));
    rules.dry_brush_water = float(ps.real("dryBrushWater"));
    if (const auto p = palette(ps))
        rules.palette = std::make_shared<sim::PaletteTable>(*p);
    return rules;
}

Temporal temporal(const config::ParamSet& ps)
{
    // (the table allows only these two: config/param_table.cpp)
    return ps.text("temporal") == "follow" ? Temporal::follow : Temporal::accumulate;
}

sim::Channels channels(const config::ParamSet& ps)
{
    sim::Channels ch;
    if (const auto p = palette(ps)) {
        ch.pigments = int(p->pigments.size());
        ch.alpha_pigment = follows(ps);  // (only follow's refresh reads it: channels.h)
    }
    return ch;
}

}  // namespace inkplay::app
