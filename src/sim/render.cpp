#include "sim/render.h"

#include "common/error.h"
#include "sim/exp_log.h"
#include "sim/math.h"
#include "sim/site_params.h"

#include "sim/planes.h"
#include "image/vector_clones.h"

#include <algorithm>
#include <vector>

namespace inkplay::sim {

namespace {

/// The darkest a unit of ink gets: an input colour channel of 0 deposits C = 1, which
/// absorbs like 1 - kDarkestInk at unit amount (black Chinese ink reflects a few per
/// cent), so that twice the ink is still darker and the tone never clips flat.
constexpr float kDarkestInk = 0.02f;

/// One row of render(): branch-free, so that it vectorises (a division by a zero
/// amount gives a value that is never selected). `px`, `pf` hold the three colour
/// pigments' rows, a row of zeros for a colour the state has no pigment for.
INKPLAY_VECTOR_CLONES
void render_row(const float* const px[3], const float* const pf[3], const float* const ps[3], const float* px_alpha,
                const float* pf_alpha, const float* ps_alpha, const float* rho, const float* s, const float* rho_trim,
                const float* grain, bool trimming, float trim_scale, float trim_bias, float* const out[4], int width)
{
    for (int x = 0; x < width; ++x) {
        const bool bare = trimming && rho_trim[x] + trim_scale * (grain[x] + trim_bias) < 0.f;
        // The ink at the site: what settled, what its water carries, and what still
        // lies in the surface water on top.
        const float amount = std::max(px_alpha[x] + pf_alpha[x] * rho[x] + ps_alpha[x] * s[x], 0.f);
        for (int c = 0; c < 3; ++c) {
            const float ink = std::max(px[c][x] + pf[c][x] * rho[x] + ps[c][x] * s[x], 0.f);
            // Its mean concentration C (thesis eq. 6: a unit amount of it shows 1 - C),
            // and Beer-Lambert in the amount: T = (1 - C)^amount.
            const float C = std::min(ink / amount, 1.f - kDarkestInk);
            const float T = exp2_exact_everywhere(amount * log2_exact_everywhere(1.f - C));
            out[c][x] = bare || !(amount > 0.f) ? 1.f : T;
        }
        out[3][x] = 1.f;
    }
}

}  // namespace

Rendered render(const State& st, const InkParams& params)
{
    const int width = st.width(), height = st.height();
    const Channels ch = st.channels;
    Rendered out;
    for (auto& p : out.rgba)
        p.allocate(width, height);  // every site is written below
    const std::vector<float> zeros(size_t(width), 0.f);
    parallel_for_index(size_t(height), [&](size_t row) {
        const int y = int(row);
        const float* px[3];
        const float* pf[3];
        const float* ps[3];
        for (int c = 0; c < 3; ++c) {
            px[c] = c < ch.pigments ? st.px[c].row(y) : zeros.data();
            pf[c] = c < ch.pigments ? st.pf[c].row(y) : zeros.data();
            ps[c] = c < ch.pigments ? st.ps[c].row(y) : zeros.data();
        }
        float* const rgba[4] = {out.rgba[0].row(y), out.rgba[1].row(y), out.rgba[2].row(y), out.rgba[3].row(y)};
        const int a = ch.alpha();
        render_row(px, pf, ps, st.px[a].row(y), st.pf[a].row(y), st.ps[a].row(y), st.rho.row(y), st.s.row(y),
                   st.rho_trim.row(y), st.grain.row(y), params.boundary_trimming, params.trim_scale, params.trim_bias,
                   rgba, width);
    });
    return out;
}

const std::vector<std::string>& aov_names()
{
    // The first ten are thesis 4.2.3's number keys 0-9.
    static const std::vector<std::string> names = {"water", "velocity", "surface", "flow",   "fixture",    "glue",
                                                   "kappa", "grain",    "alum",    "pinning", "height", "evaporation",
                                                   "motion",  "direction"};
    return names;
}

Aov aov(const State& st, const std::string& name, const InkParams* params)
{
    const Channels ch = st.channels;
    auto pigments = [&](const std::vector<Plane>& planes, Aov a) {
        const char* names[] = {"C", "M", "Y"};
        for (int c = 0; c < ch.pigments; ++c) {
            a.channels.push_back(c < 3 ? std::string(names[c]) : std::string("P").append(std::to_string(c)));
            a.planes.push_back(&planes[c]);
        }
        return a;
    };
    if (name == "water")
        return {name, {"Y"}, {&st.rho}};
    if (name == "velocity")
        return {name, {"x", "y"}, {&st.ux, &st.uy}};
    if (name == "surface")
        return {name, {"Y"}, {&st.s}};
    if (name == "flow")
        return pigments(st.pf, {name, {}, {}});
    if (name == "fixture")
        return pigments(st.px, {name, {}, {}});
    if (name == "glue")
        return {name, {"Y"}, {&st.pf[ch.glue()]}};
    if (name == "kappa")
        return {name, {"Y"}, {&st.kappa}};
    if (name == "grain")
        return {name, {"Y"}, {&st.grain}};
    if (name == "alum")
        return {name, {"Y"}, {&st.alum}};
    if (name == "pinning")
        return {name, {"Y"}, {&st.pinning}};
    if (name == "height")  // the paper's relief
        return {name, {"Y"}, {&st.relief}};
    if (name == "evaporation")  // water the last step lost to the air
        return {name, {"Y"}, {&st.evaporated}};
    if (name == "motion") {  // where each site's paper came from, in sites, y down
        if (!st.carried)
            throw Error(ErrorKind::usage, "the AOV 'motion' is the motion the paper was carried by between frames: "
                                          "it needs temporal = follow");
        return {name, {"x", "y"}, {&st.carried->moved_x, &st.carried->moved_y}};
    }
    if (name == "direction") {  // the parameters the model takes per site (art direction)
        Aov a{name, {}, {}, {}};
        InkParams none;
        InkParams& p = params ? const_cast<InkParams&>(*params) : none;  // (the table's accessors are for both)
        for (const SiteParam& s : site_params()) {
            const Plane* plane = s.at(p);
            if (!plane) {
                auto constant = std::make_shared<Plane>(st.width(), st.height(), Plane::Uninitialized{});
                constant->fill(s.value(p));
                a.owned.push_back(constant);
                plane = constant.get();
            }
            a.channels.push_back(s.name);
            a.planes.push_back(plane);
        }
        return a;
    }
    std::string list;
    for (const auto& n : aov_names()) {
        if (!list.empty())
            list += ", ";
        list += n;
    }
    throw Error(ErrorKind::usage, "unknown AOV '" + name + "' (known: " + list + ")");
}

}  // namespace inkplay::sim
