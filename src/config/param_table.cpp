#include "config/param_table.h"

#include "common/numbers.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace inkplay::config {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Range closed(double lo, double hi, std::string why = {}) { return {lo, hi, false, false, std::move(why)}; }
Range open(double lo, double hi, std::string why = {}) { return {lo, hi, true, true, std::move(why)}; }

ParamDef real(std::string name, std::string def, Range range, std::string group, std::string desc,
              std::string why = {}, int arity = 1)
{
    return {std::move(name), ParamType::real, arity, std::move(def), std::move(range), {},
            std::move(group), std::move(desc), std::move(why), {}, false, {}};
}
ParamDef integer(std::string name, std::string def, Range range, std::string group, std::string desc,
                 std::string why = {}, int arity = 1)
{
    return {std::move(name), ParamType::integer, arity, std::move(def), std::move(range), {},
            std::move(group), std::move(desc), std::move(why), {}, false, {}};
}
ParamDef boolean(std::string name, std::string def, std::string group, std::string desc)
{
    return {std::move(name), ParamType::boolean, 1, std::move(def), {}, {}, std::move(group), std::move(desc), {}, {}, false, {}};
}
ParamDef text(std::string name, std::string def, std::string group, std::string desc, std::string why = {})
{
    return {std::move(name), ParamType::text, 1, std::move(def), {}, {}, std::move(group), std::move(desc),
            std::move(why), {}, false, {}};
}
ParamDef choice(std::string name, std::string def, std::vector<std::string> choices, std::string group,
                std::string desc, std::vector<std::string> leveled = {})
{
    return {std::move(name), ParamType::choice, 1, std::move(def), {}, std::move(choices),
            std::move(group), std::move(desc), {}, std::move(leveled), false, {}};
}

/// One of the choices, or one of `leveled` followed by a level 1-9 ("zip:3").
bool is_choice(const ParamDef& def, const std::string& value)
{
    const size_t colon = value.find(':');
    const auto& names = colon == std::string::npos ? def.choices : def.leveled;
    if (std::find(names.begin(), names.end(), value.substr(0, colon)) == names.end())
        return false;
    return colon == std::string::npos || (value.size() == colon + 2 && value[colon + 1] >= '1' && value[colon + 1] <= '9');
}

std::vector<ParamDef> make_table()
{
    const std::string io = "Input and output", alpha = "Alpha (thesis 4.3.1)",
                      colour = "Colour (OpenColorIO)", paper = "Paper (thesis 4.4)", pigment = "Pigments (Kubelka-Munk)",
                      flow = "Flow (thesis 3, 4.4)", pig = "Pigment (thesis 4.4.7, MoXi)",
                      fix = "Fixture (thesis 4.3.3, MoXi)", run = "Run",
                      moving = "Moving shots (docs/motion.md)", art = "Art direction (docs/art-direction.md)";
    std::vector<ParamDef> table = {
        // --- Input and output (thesis 4.2.1) ---
        text("tiff_in", "", io, "input image, or the first image of a sequence (.tif, .tiff, .exr)"),
        text("tiff_out", "image_%04d.tif", io,
             "output pattern when no -o is given; every step is saved, numbered from 0"),
        choice("compression", "auto",
               {"auto", "none", "lzw", "zip", "jpeg", "zips", "piz", "dwaa", "dwab", "rle"}, io,
               "TIFF: none lzw zip jpeg; EXR: none zip zips piz dwaa dwab rle; zip and zips take a deflate level "
               "1-9 (zip:9 smallest); auto = none for TIFF, zip:3 for EXR",
               {"zip", "zips"}),
        choice("outputDataType", "auto", {"auto", "uint8", "uint16", "half", "float"}, io,
               "pixel type written; auto = uint8 for TIFF (thesis), half for EXR"),
        text("inputLayer", "", io, "EXR layer to read the colour from (e.g. diffuse: diffuse.R ... diffuse.A)"),
        integer("inputPart", "0", closed(0, 65535, "an EXR part index"), io, "part (subimage) of a multi-part EXR to read"),
        // --- Alpha ---
        boolean("alphaFromImage", "false", alpha, "make alpha from the colour: black is transparent (alpha = max(R, G, B))"),
        integer("maskingColourRGB", "", closed(0, 255, "8-bit RGB values"), alpha,
                "8-bit RGB colour that is transparent (unset: off)", {}, 3),
        boolean("invertAlpha", "false", alpha, "invert the existing or created alpha"),
        // --- Colour ---
        text("inputColorSpace", "", colour, "colour space of the input frames (empty: the OCIO config's file rules)"),
        text("outputColorSpace", "", colour, "colour space of the output frames (empty: the OCIO config's file rules)"),
        // --- Paper ---
        choice("paper", "sized-xuan", {"xuan", "sized-xuan", "cold-press", "hot-press", "blank"}, paper,
               "the paper: a preset of its fibres, sizing and surface and of the model parameters that belong to "
               "it (inkplay -c lists what each sets; anything set in a config file or with --set wins)"),
        text("grainTexture", "", paper,
             "a scanned paper grain (thesis 4.4.3), tiled when smaller than the frame, instead of the generated "
             "fibres; missing: blank paper and a warning"),
        text("alumTexture", "", paper,
             "save the alum texture here and reuse it on the next run (thesis 4.4.4); empty: generated each run"),
        text("pinningTexture", "", paper,
             "save the pinning texture here and reuse it on the next run (thesis 4.4.6); empty: generated each run"),
        integer("seed", "1", closed(0, 4294967295, "a 32-bit seed"), paper, "seed of the generated paper"),
        real("paperDpi", "200", closed(10, 10000), paper,
             "sites (pixels) per inch of paper: the paper's sizes below are in mm; double it for a frame of the same "
             "shot at twice the resolution", "an HD frame spans about 24 cm of paper, the size of a painting"),
        real("fibreDensity", "4", closed(0, 1000), paper, "fibres per mm^2"),
        real("fibreLength", "1.5", closed(0.01, 100), paper, "median fibre length, mm (log-normal)"),
        real("fibreLengthSpread", "0.5", closed(0, 2), paper, "log-normal sigma of the fibre length"),
        real("fibreWidth", "0.04", closed(0.001, 10), paper, "fibre width, mm"),
        real("fibreCurl", "0.12", closed(0, 1), paper,
             "mean curl index of the fibres: contour length over end-to-end distance, minus one (0: straight)",
             "what fibre analysers report for pulps: long bast fibres about 0.05, cotton 0.2"),
        real("fibreAlignment", "0", closed(0, 1), paper, "0: fibres of any orientation .. 1: all along fibreDirection"),
        real("fibreDirection", "0", closed(-180, 180), paper, "machine direction, degrees from the x axis"),
        real("flocSize", "3", closed(0.01, 1000), paper, "size of the cloudy formation (flocs), mm"),
        real("flocStrength", "0.5", closed(0, 1), paper, "0: fibres evenly spread .. 1: only in the flocs"),
        real("finesDensity", "2", closed(0, 1000), paper, "short fibre fragments (the pinning texture) per mm^2"),
        real("finesLength", "0.4", closed(0.01, 100), paper, "length of the fibre fragments, mm"),
        real("alumDensity", "1", closed(0, 1000), paper, "alum (sizing) dots per mm^2"),
        real("alumSize", "0.15", closed(0.01, 100), paper, "radius of the alum dots, mm"),
        real("feltSize", "0", closed(0, 1000), paper, "size of the felt's bumps on a watercolour paper, mm (0: none)"),
        real("feltStrength", "0", closed(0, 1), paper, "share of the felt in the paper's relief"),
        // --- Flow ---
        real("omega", "1.3", open(0, 2, "LBGK relaxation is stable only inside (0, 2); viscosity (1/omega - 1/2)/3"),
             flow, "LBGK relaxation (thesis eq. 1): 0.5 viscous, 1.5 fluent",
             "between MoXi's normal 0.5 and fluent 1.5: ink that runs, still stable at wet/dry fronts"),
        real("rho0", "1", closed(1e-3, 1e3, "the reference density divides the momentum: far from 1 the lattice leaves its stable range"), flow,
             "reference water density of the incompressible LBE (thesis eq. 2)"),
        real("alpha", "0.3", Range{0, 10, true, false, "psi = smoothstep(0, alpha, rho) needs alpha > 0"}, flow,
             "advection reduction psi = smoothstep(0, alpha, rho) (thesis eq. 12); published 0.2 .. 0.5"),
        real("speedScale", "1.85", closed(0.1, 4, "thesis 5.1: values above 1.85-2 leave gaps"), flow,
             "thesis 5.1: pigment velocity = speedScale x lattice velocity",
             "the thesis' own example (Fig. 5): pigment keeps up with the water, no gaps yet"),
        real("initialVelocity", "0, 0", closed(-4, 4, "in pigment sites per step; the lattice clamps at 0.15 x speedScale"),
             flow, "velocity imposed on the sites a frame deposits on (x, y; y grows downwards)", {}, 2),
        real("k1", "0", closed(-1, 10), flow, "blocking kappa = k1 + k2 G + k3 A + k4 g + k5 h (thesis eq. 10)",
             "no blocking of its own: blank paper lets water run freely; the textures do the blocking"),
        real("k2", "0.25", closed(-10, 10), flow, "blocking weight of the paper grain G",
             "the grain's contrast must show as flow channels: the feathery pattern"),
        real("k3", "0.4", closed(-10, 10), flow, "blocking weight of the alum A",
             "alum dots block about half of a link"),
        real("k4", "0.3", closed(-10, 10), flow, "blocking weight of the flow glue g",
             "glue thickens ink: with glueAmount 0.3 it adds about 0.09"),
        real("k5", "0.05", closed(-10, 10), flow, "blocking weight of the fixed constituents h",
             "settled pigment clogs the fibres a little"),
        real("pinningKappa", "10", closed(1, 1e6, "a pinning site must block its links fully"), flow,
             "kappa of a pinning site (thesis 4.4.6); links are clamped to 1",
             "any value >= 2 blocks every link whatever the neighbour; 10 leaves margin"),
        real("q1", "0.12", closed(0, 10), flow, "pinning threshold sigma = q1 + q2 h + q3 lerp(G, P, smoothstep(0, theta, g))",
             "fronts stop once the water behind them is this thin: with waterAmount 2.5 a stroke spreads by about its own width"),
        real("q2", "0", closed(0, 10), flow, "pinning weight of the fixed constituents h (published: 0)"),
        real("q3", "0.3", closed(0, 10), flow, "pinning weight of the grain/pinning texture (published 0 for smooth fronts)",
             "toes need the pinning texture to vary sigma by more than q1"),
        real("theta", "0.15", Range{0, 10, true, false, {}}, flow, "glue concentration at which sigma follows the pinning texture alone",
             "glueAmount 0.3 is above it: gluey ink makes toes"),
        real("epsilonS", "0.001", closed(0, 0.1, "evaporation per step; published 0 .. 0.005"), flow,
             "surface evaporation: water each wet site loses per step (published 0 .. 0.005)",
             "half of MoXi's 0.002: the ink spreads before it dries, and a drop 100 sites across still dries in "
             "under 2000 steps (docs/look.md)"),
        real("epsilonB", "0.02", closed(0, 1, "water per step, like epsilonS"), flow,
             "boundary evaporation: water a wet site loses per step in addition where dry paper is near it "
             "(x the share of dry paper around it over the band edgeBand)",
             "MoXi publishes 5e-5, for a loss of bounced distributions; as a rate at the boundary it darkens the "
             "rim, but barely (tests/unit/sim_effects_test.cpp); 0.02 over the band gives the rim of real ink "
             "(docs/look.md): the water that flows out to replace what evaporates there brings its pigment"),
        real("edgeBand", "2.5", closed(0.5, 4, "sites: the band reaches 2.5 x this inwards, at most 10 sites"), flow,
             "width of the band near dry paper over which epsilonB acts: the sigma, in sites, of the Gaussian that "
             "weighs the dry paper around each site (normalised so that a straight edge loses epsilonB x 0.3 per "
             "step and site of its length)",
             "a drop evaporates fastest near its edge and less further in (Deegan 1997): the rim darkens as a band "
             "a few sites wide, not as a one-site line"),
        real("epsilonRelief", "0.5", closed(0, 1), flow,
             "how much the paper's relief varies the surface evaporation: epsilonS x (1 + epsilonRelief (2 relief - "
             "1)); unless set, 0 with a palette of granulating pigments (they show the relief by settling in its valleys)",
             "the peaks dry first and draw pigment to them: the paper shows in the dried ink (texture ~0.1)"),
        // --- Pigment ---
        real("pfBackDistribution", "2.5", closed(0, 8), pig,
             "thesis: scale of the back-trace distance of pigment advection; the conservative transport carries "
             "pigment with the water that crosses each link and has no back trace, so it is read and has no effect "
             "(docs/model.md, \"Conservative transport\")"),
        real("pigmentDiffusion", "0.2", closed(0, 0.25, "explicit diffusion on the lattice is stable and keeps "
             "amounts non-negative only up to about 0.3"), pig,
             "diffusivity of pigment in the water, sites^2 per step (between wet sites only; conserved)",
             "spreads what the drying edge gathers over a band a few sites wide, instead of one black site"),
        real("gamma", "0.1", closed(0, 1), pig, "hindrance in fast flow: pf = lerp(pf*, pf, gamma*)",
             "pigment follows moving water almost fully: it reaches the front, where it darkens"),
        real("varsigma", "0.01", Range{0, 10, true, false, {}}, pig, "speed at which hindrance reaches gamma",
             "only nearly still water (below 0.01 sites per step) holds its pigment back: light fringe"),
        // --- Fixture ---
        real("eta", "0.0005", closed(0, 1), fix, "least fraction of flow pigment that settles per step",
             "a slow constant settling, so still water stains too, slow enough that most pigment is still in the "
             "water when the drying flow carries it to the rim (at 0.002 it settles where it landed: no band)"),
        real("mu", "0.15", closed(0, 1), fix, "water depth below which settling speeds up",
             "pigment settles in the thin water near the edges first"),
        real("xi", "1", closed(0, 100), fix, "how much glue raises mu (faster settling with glue)",
             "gluey ink (0.3) settles in water up to 0.45 deep"),
        real("fibreFixture", "0.3", closed(0, 1), fix,
             "how much faster pigment settles on fibres than between them: the fixture's rate times (1 - fibreFixture (1 - G)), over its mean on the paper",
             "pigment adsorbs on fibres: 30 % slower in the voids than on them, so a flat wash dries showing the paper (std / mean 0.03-0.04, docs/look.md)"),
        boolean("boundaryTrimming", "false", fix, "MoXi's boundary trimming: bare paper where rho_trim + trimScale (G + trimBias) < 0"),
        real("trimScale", "0.02", closed(0, 10), fix, "trimming: how much the grain moves the trimmed edge (MoXi rscale)",
             "sites that never held more than about 0.01 water are trimmed"),
        real("trimBias", "-0.5", closed(-1, 1), fix, "trimming: grain offset (MoXi rbias); -0.5 centres the grain",
             "grain below the middle trims, above it keeps: the edge follows the fibres"),
        // --- Surface ---
        real("pi", "1", Range{0, 10, true, false, {}}, flow, "capacity of the paper fibres (thesis eq. 7); published 1"),
        real("lambda", "0.5", Range{0, 10, true, false, "receptivity divides by lambda; published 0.3 .. 1"}, flow,
             "receptivity: a deposit is masked by max(1 - rho/lambda, baseMask)", "mid of the published 0.3 .. 1"),
        real("baseMask", "0.1", closed(0, 1), flow, "receptivity of soaked paper (published 0.1)"),
        real("waterAmount", "2.5", closed(0, 10), flow,
             "water a fully opaque input pixel deposits (temporal follow: 0.3 unless set)",
             "more than the fibres hold (pi = 1): the surface keeps a reservoir that feeds the flow, like a loaded "
             "brush; follow inks each site once, as a pen draws a line, which keeps a drawn stroke's width and "
             "colour"),
        real("dryBrushWater", "0", closed(0, 10), flow,
             "dry-brush (Curtis 1997): a brush carrying waterAmount below this touches only the paper's peaks, "
             "of height >= 1 - waterAmount / dryBrushWater (see --aov height); 0: off"),
        real("glueAmount", "0.3", closed(0, 1), flow, "glue concentration of the deposited water",
             "twice theta: ink with binder (thesis 2.1), so fronts follow the pinning texture: toes"),
        // --- Pigments (docs/pigments.md) ---
        text("pigments", "dye-cyan, dye-magenta, dye-yellow", pigment,
             "the palette a frame's colour is split into, rendered by Kubelka-Munk: up to 8 of the library's "
             "pigments (inkplay -c lists them), comma-separated; none: each colour channel is one ink, rendered as "
             "1 - C (thesis eq. 6; InkPlay's default before the palettes)",
             "three dyes that reproduce the thesis ink's look (docs/pigments.md)"),
        real("pigmentRate", "0.5", closed(0, 100), pigment,
             "a palette's pigments settle out of wet paper at pigmentRate x density x (1 - height x granularity) a "
             "step and lift off it at pigmentRate x density x (1 + (height - 1) x granularity) / staining (Curtis "
             "1997 4.5); 0: only MoXi's fixture", "tuned by the granulation and lifting tests (docs/pigments.md)"),
        {"pigment", ParamType::records, 10, "", closed(0, 1e4), {}, pigment,
         "a pigment of the config's own, for `pigments` (one line each): name, K for R G B, S for R G B, density, "
         "staining, granularity (Curtis 1997's quantities, docs/pigments.md)", {}, {}, false, {}},
        real("liftShare", "0.5", closed(0, 1), pigment,
             "water wetting a dried wash again lifts liftShare x (1 + (height - 1) x granularity) / staining of it "
             "once (the part that did not stain); the rest stays under the new wash (glazing)",
             "half of a non-staining pigment (staining 1), a ninth of burnt umber's (9.3): the lifting test"),
        real("paperColour", "1, 1, 1", closed(0, 1, "a reflectance"), pigment,
             "the paper's reflectance (R, G, B) under a palette's pigments", {}, 3),
        // --- Run ---
        integer("simStepExit", "0", closed(0, 1e9, "a frame count (a billion frames: years of a farm)"), run,
                "output frames to run (the thesis' steps: each runs stepsPerFrame simulation steps); 0: through the "
                "last input frame, or 200 for a single image"),
        integer("stepsPerFrame", "1", closed(1, 100000), run, "simulation steps per output frame"),
        // --- Moving shots (docs/motion.md) ---
        choice("temporal", "accumulate", {"accumulate", "follow"}, moving,
               "accumulate: one sheet of paper fixed to the screen, every frame stamped on it (thesis); follow: the "
               "paper and its ink carried along the motion vectors between frames"),
        real("refreshRate", "0.45", closed(0, 1), moving,
             "follow: on sites a frame covers that the carried paper covered too, the share of the carried ink's "
             "colour the frame's own replaces each frame (newly covered sites get all of the frame's)",
             "a shadow that moves off a surface leaves it within 4 frames (its density within 10 % of the lit "
             "surface's, docs/model.md), while the density the simulation made stays"),
        choice("paperFollow", "content", {"content", "camera", "screen"}, moving,
               "follow: the paper moves with the picture's content, with the camera only (the vectors' global "
               "motion), or stays on the screen"),
        real("paperStretch", "0.5", closed(0.01, 100), moving,
             "follow: paper stretched or squeezed by more than this (0.5: by half) is regenerated"),
        integer("paperRegenerateFrames", "8", closed(1, 10000), moving,
                "follow: frames over which stretched paper fades into fresh paper (no pop)"),
        real("motionMargin", "32", closed(0, 100000), moving,
             "follow: empty paper (alpha below a half) this many sites around content moves with the nearest "
             "content, so the ink that bleeds out of a moving thing goes along instead of staying behind",
             "past how far ink bleeds out of a frame's stamp in a few hundred steps; between two things that move "
             "apart the paper tears halfway (fresh paper there)"),
        real("disocclusionTolerance", "1", closed(0, 1e4), moving,
             "follow: pixels (plus a quarter of the motion) by which a frame's vectors may disagree with its "
             "neighbour's before the site counts as content coming out from behind another (fresh paper, no ink)"),
    };
    table.push_back(text("cryptomatte", "CryptoObject", art,
                         "the Cryptomatte whose names 'object ...' lines select (a view layer's prefix may be left "
                         "out: CryptoObject finds ViewLayer.CryptoObject)"));
    for (const char* name : {"waterAmount", "glueAmount", "lambda", "epsilonS", "epsilonB", "eta", "mu", "xi", "omega", "k1", "k2",
                             "k3", "k4", "k5", "q1", "gamma", "varsigma", "speedScale"})
        for (ParamDef& def : table)
            if (def.name == name)
                def.mappable = true;
    for (size_t i = 0, n = table.size(); i < n; ++i) {
        if (!table[i].mappable)
            continue;
        const std::string target = table[i].name;
        table.push_back({"map " + target, ParamType::map, 3, "", table[i].range, {}, art,
                         target + " per site from a channel of the input frames (ctrl.R) or of a sequence "
                                  "(ctrl.#.exr:R): its 0 .. 1 (or from .. to) onto lo .. hi",
                         {}, {}, false, target});
        table.push_back({"object " + target, ParamType::overrides, 2, "", table[i].range, {}, art,
                         target + " inside Cryptomatte objects (names, wildcards), blended by their coverage",
                         {}, {}, false, target});
        table.push_back({"matte " + target, ParamType::overrides, 2, "", table[i].range, {}, art,
                         target + " inside mattes given as channels (alpha2.A), blended by their coverage",
                         {}, {}, false, target});
    }
    // A paper per object (docs/art-direction.md "Papers per object"): a preset's
    // textures blended in by coverage, with its per-site parameters; no map (a paper is
    // a choice, not a number).
    const ParamDef paper_def =
        *std::find_if(table.begin(), table.end(), [](const ParamDef& d) { return d.name == "paper"; });
    table.push_back({"object paper", ParamType::overrides, 2, "", paper_def.range, paper_def.choices, art,
                     "a paper preset inside Cryptomatte objects: its textures and its per-site parameters, blended by "
                     "their coverage", {}, {}, false, "paper"});
    table.push_back({"matte paper", ParamType::overrides, 2, "", paper_def.range, paper_def.choices, art,
                     "a paper preset inside mattes given as channels (alpha2.A), blended by their coverage", {}, {},
                     false, "paper"});
    for (const std::string p : {"motion", "velocity"}) {
        const bool motion = p == "motion";
        const std::string what = motion ? "the motion vectors" : "the velocity",
                          whose = motion ? "the motion vectors'" : "the velocity's";
        table.push_back(choice(p + "Vectors", "none",
                               {"none", "blender", "nuke-backward", "nuke-forward", "arnold", "vray", "custom"}, moving,
                               motion ? "the renderer whose motion vectors the frames carry, for temporal follow "
                                        "(inkplay -c lists what each sets; never guessed)"
                                      : "the convention of a layer whose vectors push the ink (imposed on the sites "
                                        "a frame deposits on): motion vectors, or a flow map painted as a custom "
                                        "layer"));
        table.push_back(text(p + "Sequence", "", moving,
                             "a separate sequence (pattern) holding " + what + "; empty: the input frames"));
        table.push_back(text(p + "Layer", "", moving,
                             "layer of " + what + " ('*.Vector': the one layer named so); empty: channels by full name"));
        table.push_back(text(p + "X", "", moving, "channel of " + whose + " x (in the layer)"));
        table.push_back(text(p + "Y", "", moving, "channel of " + whose + " y (in the layer)"));
        if (motion) {
            table.push_back(text(p + "ReverseX", "", moving,
                                 "channel of the vectors of the other direction, x ('-Z': negated); empty: none"));
            table.push_back(text(p + "ReverseY", "", moving, "channel of the other direction's y"));
        }
        table.push_back(choice(p + "Direction", "backward", {"backward", "forward"}, moving,
                               "what a pixel's vector points to: where it was in the previous frame, or where it "
                               "will be in the next"));
        table.push_back(choice(p + "YAxis", "up", {"up", "down"}, moving, "which way the vectors' y grows"));
        table.push_back(real(p + "Scale", "1", closed(-1e4, 1e4), moving,
                             motion ? "factor to pixels (0.5 for a 180-degree shutter's vectors)"
                                    : "factor from pixels per frame to pigment sites per step (divided by "
                                      "stepsPerFrame): 1 pushes the ink at the content's speed"));
        table.push_back(boolean(p + "Premultiplied", "false", moving, "the vectors are multiplied by alpha"));
    }
    return table;
}

bool parse_double(const std::string& s, double& out)
{
    const auto value = parse_number(s);
    if (value)
        out = *value;
    return bool(value);
}

bool parse_bool(const std::string& s, bool& out)
{
    const std::string v = OIIO::Strutil::lower(s);
    if (v == "1" || v == "true" || v == "yes" || v == "on") return out = true, true;
    if (v == "0" || v == "false" || v == "no" || v == "off") return out = false, true;
    return false;
}

std::string format_number(double v)
{
    return OIIO::Strutil::fmt::format("{:g}", v);
}

}  // namespace

const std::vector<ParamDef>& param_table()
{
    static const std::vector<ParamDef> table = make_table();
    return table;
}

std::vector<const ParamDef*> mappable_params()
{
    std::vector<const ParamDef*> out;
    for (const ParamDef& def : param_table())
        if (def.mappable)
            out.push_back(&def);
    return out;
}

std::string mappable_names()
{
    std::vector<std::string> names;
    for (const ParamDef* def : mappable_params())
        names.push_back(def->name);
    return OIIO::Strutil::join(names, ", ");
}

std::string normalize_key(std::string_view key)
{
    std::string out;
    for (char c : key)
        if (c != ' ' && c != '\t' && c != '_')
            out += char(std::tolower((unsigned char)c));
    return out;
}

const ParamDef* find_param(std::string_view key)
{
    const std::string k = normalize_key(key);
    for (const ParamDef& def : param_table())
        if (normalize_key(def.name) == k)
            return &def;
    return nullptr;
}

std::optional<std::string> suggest_param(std::string_view key)
{
    const std::string k = normalize_key(key);
    const ParamDef* best = nullptr;
    size_t best_distance = 0;
    for (const ParamDef& def : param_table()) {
        const size_t d = OIIO::Strutil::edit_distance(k, normalize_key(def.name));
        if (!best || d < best_distance)
            best = &def, best_distance = d;
    }
    // Close enough to be a typo: a third of the name, at least two edits.
    if (best && best_distance <= std::max<size_t>(2, k.size() / 3))
        return best->name;
    return std::nullopt;
}

std::string describe_range(const ParamDef& def)
{
    if (def.type == ParamType::choice) {
        std::vector<std::string> shown;
        for (const auto& c : def.choices)
            shown.push_back(std::find(def.leveled.begin(), def.leveled.end(), c) == def.leveled.end() ? c
                                                                                                    : c + "[:1-9]");
        return OIIO::Strutil::join(shown, "|");
    }
    if (def.type == ParamType::boolean)
        return "true|false";
    if (def.type == ParamType::text)
        return "";
    if (def.type == ParamType::map || def.type == ParamType::overrides)
        return describe_range(*find_param(def.target));
    const Range& r = def.range;
    const bool has_min = std::isfinite(r.min), has_max = std::isfinite(r.max);
    if (has_min && has_max)
        return std::string(r.min_open ? "(" : "[") + format_number(r.min) + ", " + format_number(r.max)
               + (r.max_open ? ")" : "]");
    if (has_min)
        return (r.min_open ? "> " : ">= ") + format_number(r.min);
    if (has_max)
        return (r.max_open ? "< " : "<= ") + format_number(r.max);
    return "any";
}

std::string describe_syntax(const ParamDef& def)
{
    const char* type = "";
    switch (def.type) {
    case ParamType::real: type = "<real>"; break;
    case ParamType::integer: type = "<integer>"; break;
    case ParamType::boolean: type = "<true|false>"; break;
    case ParamType::text: type = "<text>"; break;
    case ParamType::choice: type = "<choice>"; break;
    case ParamType::map:
    case ParamType::overrides:
    case ParamType::records: break;
    }
    if (def.type == ParamType::records)
        return def.name + ", <name>, <K r>, <K g>, <K b>, <S r>, <S g>, <S b>, <density>, <staining>, <granularity>";
    if (def.type == ParamType::map)
        return def.name + ", <channel>, <lo>, <hi>[, <from>, <to>]";
    if (def.type == ParamType::overrides)
        return def.name + (def.name.rfind("object", 0) == 0 ? ", <name>" : ", <channel>") + ", <value>[, ...]";
    std::string s = def.name;
    for (int i = 0; i < def.arity; ++i)
        s += std::string(", ") + type;
    return s;
}

namespace {

/// A value of `target` (its own validation: a number in its range).
std::optional<std::string> validate_value(const ParamDef& target, const std::string& v, const char* what)
{
    if (auto problem = validate(target, {v}))
        return OIIO::Strutil::fmt::format("{} {}: {}", what, v, *problem);
    return std::nullopt;
}

std::optional<std::string> validate_map(const ParamDef& def, const std::vector<std::string>& values)
{
    using OIIO::Strutil::fmt::format;
    if (values.size() != 3 && values.size() != 5)
        return format("expected a channel, lo and hi (and optionally from and to), found {} value{}", values.size(),
                      values.size() == 1 ? "" : "s");
    const std::string& source = values[0];
    const size_t colon = source.rfind(':');
    if (source.empty() || (colon != std::string::npos && (colon == 0 || colon + 1 == source.size())))
        return format("'{}' is not a channel (ctrl.R) or a sequence and its channel (ctrl.#.exr:R)", source);
    const ParamDef& target = *find_param(def.target);
    for (size_t i = 1; i < 3; ++i)
        if (auto problem = validate_value(target, values[i], i == 1 ? "lo" : "hi"))
            return problem;
    if (values.size() == 5) {
        double from, to;
        if (!parse_double(values[3], from) || !parse_double(values[4], to))
            return format("from and to ('{}', '{}') must be numbers: the channel's values that give lo and hi",
                          values[3], values[4]);
        if (from == to)
            return format("from and to are both {}: the channel's values that give lo and hi must differ", values[3]);
    }
    return std::nullopt;
}

std::optional<std::string> validate_overrides(const ParamDef& def, const std::vector<std::string>& values)
{
    using OIIO::Strutil::fmt::format;
    const bool objects = def.name.rfind("object", 0) == 0;
    if (values.empty() || values.size() % 2 != 0)
        return format("expected pairs of {} and value, found {} value{}", objects ? "object name" : "channel",
                      values.size(), values.size() == 1 ? "" : "s");
    for (size_t i = 0; i < values.size(); i += 2) {
        if (values[i].empty())
            return format("value {}: an empty {}", i + 1, objects ? "object name" : "channel");
        if (auto problem = validate_value(*find_param(def.target), values[i + 1], values[i].c_str()))
            return problem;
    }
    return std::nullopt;
}

/// Records of a name and numbers in the range (pigment: granularity at most 1, staining
/// above 0 too).
std::optional<std::string> validate_records(const ParamDef& def, const std::vector<std::string>& values)
{
    using OIIO::Strutil::fmt::format;
    const size_t n = size_t(def.arity);
    if (values.empty() || values.size() % n != 0)
        return format("expected {} values (a name and {} numbers: {}), found {}", n, n - 1,
                      describe_syntax(def).substr(def.name.size() + 2), values.size());
    for (size_t first = 0; first < values.size(); first += n) {
        if (values[first].empty())
            return std::string("a record needs a name first");
        for (size_t i = first + 1; i < first + n; ++i) {
            double d;
            if (!parse_double(values[i], d))
                return format("{}: '{}' is not a number", values[first], values[i]);
            if (!(d >= def.range.min && d <= def.range.max))
                return format("{}: {} is outside {}", values[first], values[i], describe_range(def));
        }
        double staining = 0, granularity = 0;
        parse_double(values[first + 8], staining);
        parse_double(values[first + 9], granularity);
        if (!(staining > 0))
            return format("{}: staining {} must be above 0 (lifting divides by it)", values[first], values[first + 8]);
        if (granularity > 1)
            return format("{}: granularity {} is a share, at most 1", values[first], values[first + 9]);
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const ParamDef& def, const std::vector<std::string>& values)
{
    using OIIO::Strutil::fmt::format;
    if (def.type == ParamType::records)
        return validate_records(def, values);
    if (def.type == ParamType::map)
        return validate_map(def, values);
    if (def.type == ParamType::overrides)
        return validate_overrides(def, values);
    if ((int)values.size() != def.arity)
        return format("expected {} value{}, found {}", def.arity, def.arity == 1 ? "" : "s", values.size());
    for (const std::string& v : values) {
        switch (def.type) {
        case ParamType::text:
        case ParamType::map:
        case ParamType::overrides:
        case ParamType::records:
            break;
        case ParamType::choice: {
            if (!is_choice(def, OIIO::Strutil::lower(v)))
                return format("'{}' is not one of {}", v, describe_range(def));
            break;
        }
        case ParamType::boolean: {
            bool b;
            if (!parse_bool(v, b))
                return format("'{}' is not a boolean (true, false, yes, no, on, off, 1, 0)", v);
            break;
        }
        case ParamType::real:
        case ParamType::integer: {
            double d;
            if (!parse_double(v, d))
                return format("'{}' is not a number", v);
            if (def.type == ParamType::integer && d != std::floor(d))
                return format("'{}' is not a whole number", v);
            const Range& r = def.range;
            const bool low = r.min_open ? !(d > r.min) : !(d >= r.min);
            const bool high = r.max_open ? !(d < r.max) : !(d <= r.max);
            if (low || high)
                return format("{} is outside {}{}", v, describe_range(def), r.why.empty() ? "" : ": " + r.why);
            break;
        }
        }
    }
    return std::nullopt;
}

}  // namespace inkplay::config
