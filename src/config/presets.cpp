#include "config/presets.h"

#include "common/error.h"

#include <OpenImageIO/strutil.h>

namespace inkplay::config {

namespace {

std::vector<Preset> papers()
{
    // Measured with scripts/look_stats.py on a drop 100 sites across (docs/look.md,
    // tests/look/): the values that give each paper its spread, front and rim. The
    // watercolour papers hold the water in a smaller stain, which dries slower: their
    // surface evaporation is higher, so that a drop dries within 2000 steps on each.
    return {
        {"xuan",
         "raw rice paper: long thin fibres, little sizing; ink spreads far with feathery, branching fronts",
         {{"fibreDensity", "1.5"}, {"fibreLength", "2.5"}, {"fibreWidth", "0.03"}, {"fibreCurl", "0.05"}, {"flocSize", "4"},
          {"flocStrength", "0.6"}, {"finesDensity", "3"}, {"alumDensity", "0.2"}, {"k2", "0.1"}, {"k4", "0.1"},
          {"q1", "0.03"}, {"q3", "0.5"}}},
        {"sized-xuan", "rice paper with some sizing: ink spreads less, its fronts still follow the fibres",
         {{"fibreDensity", "1.5"}, {"fibreLength", "2.5"}, {"fibreWidth", "0.03"}, {"fibreCurl", "0.05"}, {"flocSize", "4"},
          {"flocStrength", "0.6"}, {"finesDensity", "3"}, {"alumDensity", "1"}, {"k2", "0.15"}, {"k4", "0.2"},
          {"q1", "0.06"}, {"q3", "0.5"}}},
        {"cold-press", "watercolour paper, sized and textured: a felt surface, crisper edges",
         {{"fibreDensity", "3"}, {"fibreLength", "1"}, {"fibreWidth", "0.04"}, {"fibreCurl", "0.15"}, {"flocSize", "2"},
          {"flocStrength", "0.3"}, {"finesDensity", "1"}, {"alumDensity", "4"}, {"feltSize", "1.2"},
          {"feltStrength", "0.7"}, {"fibreFixture", "0.4"}, {"k1", "0.05"}, {"k2", "0.2"}, {"k4", "0.3"}, {"q1", "0.12"}, {"q3", "0.2"},
          {"epsilonS", "0.0015"}}},
        {"hot-press", "watercolour paper, sized and smooth: the least spread, the crispest edges",
         {{"fibreDensity", "3"}, {"fibreLength", "0.8"}, {"fibreWidth", "0.04"}, {"fibreCurl", "0.12"}, {"flocSize", "1.5"},
          {"flocStrength", "0.2"}, {"finesDensity", "0.5"}, {"alumDensity", "6"}, {"k1", "0.1"}, {"k2", "0.2"},
          {"k4", "0.3"}, {"q1", "0.15"}, {"q3", "0.1"}, {"epsilonS", "0.0015"}}},
        {"blank", "the thesis' uniform fallback: no fibres, no sizing (every site alike)", {}},
    };
}

/// The renderers' motion vectors (docs/motion.md), as parameters of `prefix` ("motion",
/// "velocity"). Direction: what a pixel's vector points to, its position in the
/// previous frame (backward) or the next (forward). The reverse channels (motion only)
/// hold the other direction, where a renderer writes both: a leading '-' negates one.
/// Blender's was read off frames Blender 3.4 rendered (tests/e2e/test_motion.py); the
/// others follow their renderers' documentation.
std::vector<Preset> conventions(const std::string& p, bool reverse)
{
    auto preset = [&](std::string name, std::string description,
                      std::vector<std::pair<std::string, std::string>> values, std::pair<std::string, std::string> rev) {
        if (reverse && !rev.first.empty()) {
            values.push_back({p + "ReverseX", rev.first});
            values.push_back({p + "ReverseY", rev.second});
        }
        return Preset{std::move(name), std::move(description), std::move(values)};
    };
    return {
        preset("none", "no vectors", {}, {}),
        preset("blender",
               "Cycles' Vector pass: X, Y = previous position - this one, Z, W = this one - the next, pixels, y up",
               {{p + "Layer", "*.Vector"}, {p + "X", "X"}, {p + "Y", "Y"}, {p + "Direction", "backward"},
                {p + "YAxis", "up"}},
               {"-Z", "-W"}),
        preset("nuke-backward", "Nuke's backward.u/v (previous position - this one), forward.u/v, pixels, y up",
               {{p + "X", "backward.u"}, {p + "Y", "backward.v"}, {p + "Direction", "backward"},
                {p + "YAxis", "up"}},
               {"forward.u", "forward.v"}),
        preset("nuke-forward", "Nuke's forward.u/v (next position - this one), backward.u/v, pixels, y up",
               {{p + "X", "forward.u"}, {p + "Y", "forward.v"}, {p + "Direction", "forward"},
                {p + "YAxis", "up"}},
               {"backward.u", "backward.v"}),
        preset("arnold",
               "Arnold's motionvector AOV: R, G = the motion over a [0, 1] shutter, pixels, y up (" + p
                   + "Scale 0.5 for a 180-degree shutter)",
               {{p + "Layer", "motionvector"}, {p + "X", "R"}, {p + "Y", "G"}, {p + "Direction", "forward"},
                {p + "YAxis", "up"}},
               {"", ""}),
        preset("vray", "V-Ray's Velocity element: R, G = this position to the next, pixels, y up (unclamped)",
               {{p + "Layer", "velocity"}, {p + "X", "R"}, {p + "Y", "G"}, {p + "Direction", "forward"},
                {p + "YAxis", "up"}},
               {"", ""}),
        preset("custom", "the layer, channels, direction, y axis, scale and premultiplication set one by one", {}, {}),
    };
}

/// What each way of treating a moving shot sets. Follow lays each site's ink once, where
/// a frame first covers it, as a pen or a brush drawing along does (a write-on, a moving
/// object's leading edge): a line of ink the paper takes in where it lands, not the pool
/// of a loaded brush that accumulate's drops are (waterAmount 2.5). Measured on a stroke
/// drawn over 8 frames (tests/e2e/test_motion.py): at 2.5 it spreads to over 3 times its
/// rendered width (to the frame's edges) and dries pale (CIE76 49 from the render's colour), at 0.3 it keeps its
/// width and dries within 15 of the render's colour.
std::vector<Preset> temporal_modes()
{
    return {
        {"accumulate", "one sheet fixed to the screen, every frame stamped on it", {}},
        {"follow", "the paper and its ink carried along the motion; each site inked once, a pen's line",
         {{"waterAmount", "0.3"}}},
    };
}

}  // namespace

const std::vector<PresetFamily>& preset_families()
{
    static const std::vector<PresetFamily> families = {
        {"paper", "Papers (paper, <name>)", papers()},
        {"motionVectors", "Motion vectors (motionVectors, <name>)", conventions("motion", true)},
        {"velocityVectors", "Velocity layers (velocityVectors, <name>)", conventions("velocity", false)},
        {"temporal", "Moving shots (temporal, <name>)", temporal_modes()},
    };
    return families;
}

void apply_presets(ParamSet& params)
{
    for (const PresetFamily& family : preset_families()) {
        const std::string name = params.text(family.selector);
        const Preset* chosen = nullptr;
        for (const Preset& preset : family.presets)
            if (preset.name == name)
                chosen = &preset;
        if (!chosen)
            throw Error(ErrorKind::internal, "no " + family.selector + " preset named " + name);
        const std::string origin = family.selector + " " + name;
        for (const auto& [key, value] : chosen->values) {
            const ParamDef* def = find_param(key);
            if (!def)
                throw Error(ErrorKind::internal, origin + " sets an unknown parameter " + key);
            if (params.origin(key) != "default")
                continue;  // the user's value wins
            if (auto problem = params.set(*def, {value}, origin))
                throw Error(ErrorKind::internal, origin + ": " + key + ": " + *problem);
        }
    }
}

ParamSet with_paper(const ParamSet& params, const std::string& paper)
{
    ParamSet out = params;
    const PresetFamily& papers = preset_families().front();
    for (const Preset& preset : papers.presets)
        for (const auto& [key, value] : preset.values)
            if (out.origin(key).rfind("paper ", 0) == 0) {  // the shot's paper's, not the user's
                const ParamDef& def = *find_param(key);
                if (auto problem = out.set(def, {def.default_value}, "default"))
                    throw Error(ErrorKind::internal, key + ": " + *problem);
            }
    if (auto problem = out.set(*find_param(papers.selector), {paper}, "object paper"))
        throw Error(ErrorKind::internal, "paper " + paper + ": " + *problem);
    apply_presets(out);
    return out;
}

}  // namespace inkplay::config
