#include "sim/render.h"

#include "common/error.h"
#include "sim/exp_log.h"
#include "sim/follow/lag.h"
#include "sim/pigment/kubelka_munk.h"
#include "sim/pigment/palette_fit.h"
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

/// One row of a palette's render (docs/pigments.md): each pigment's amount at the site
/// in the present wash (what settled, what its water carries, what lies in the surface
/// water) and in the washes dried under it; each layer's K and S the pigments' summed by
/// amount (Kubelka-Munk), the present one stacked on the dried one (glazing), over the
/// paper.
void render_palette_row(const State& st, const Palette& palette, int y, const InkParams& params,
                        float* const out[4])
{
    const int n = int(palette.pigments.size());
    const int layered = int(st.under.size());  // (a state without the dried layer: one layer)
    const float *rho = st.rho.row(y), *s = st.s.row(y), *rho_trim = st.rho_trim.row(y), *grain = st.grain.row(y);
    for (int x = 0; x < st.width(); ++x) {
        const bool bare =
            params.boundary_trimming && rho_trim[x] + params.trim_scale * (grain[x] + params.trim_bias) < 0.f;
        float k[3] = {0.f, 0.f, 0.f}, sc[3] = {0.f, 0.f, 0.f}, k_under[3] = {0.f, 0.f, 0.f}, s_under[3] = {0.f, 0.f, 0.f};
        for (int i = 0; i < n; ++i) {
            const float amount =
                bare ? 0.f : std::max(st.px[i].row(y)[x] + st.pf[i].row(y)[x] * rho[x] + st.ps[i].row(y)[x] * s[x], 0.f);
            const float dried = bare || layered == 0 ? 0.f : std::max(st.under[size_t(i)].row(y)[x], 0.f);
            const Pigment& p = palette.pigments[size_t(i)];
            for (int c = 0; c < 3; ++c) {
                k[c] += amount * p.k[size_t(c)];
                sc[c] += amount * p.s[size_t(c)];
                k_under[c] += dried * p.k[size_t(c)];
                s_under[c] += dried * p.s[size_t(c)];
            }
        }
        for (int c = 0; c < 3; ++c) {
            const km::Layer wash = km::layer(k[c], sc[c], 1.f), below = km::layer(k_under[c], s_under[c], 1.f);
            out[c][x] = km::over(km::stack(wash, below), palette.paper[size_t(c)]);
        }
        out[3][x] = 1.f;
    }
}

}  // namespace

namespace {

Rendered render_at_sites(const State& st, const InkParams& params)
{
    const int width = st.width(), height = st.height();
    const Channels ch = st.channels;
    Rendered out;
    for (auto& p : out.rgba)
        p.allocate(width, height);  // every site is written below
    if (params.palette) {
        if (int(params.palette->pigments.size()) != ch.pigments)
            throw Error(ErrorKind::internal, "a palette of another size than the pigments carried");
        parallel_for_index(size_t(height), [&](size_t row) {
            float* const rgba[4] = {out.rgba[0].row(int(row)), out.rgba[1].row(int(row)), out.rgba[2].row(int(row)),
                                    out.rgba[3].row(int(row))};
            render_palette_row(st, *params.palette, int(row), params, rgba);
        });
        return out;
    }
    if (!ch.alpha_pigment)
        throw Error(ErrorKind::internal, "the thesis' render reads the alpha pigment, which this state does not carry");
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

}  // namespace

const std::vector<std::string>& aov_names()
{
    // The first ten are thesis 4.2.3's number keys 0-9.
    static const std::vector<std::string> names = {"water", "velocity", "surface", "flow",   "fixture",    "glue",
                                                   "kappa", "grain",    "alum",    "pinning", "height", "evaporation",
                                                   "motion",  "direction",  "pigments"};
    return names;
}

namespace {

Aov aov_at_sites(const State& st, const std::string& name, const InkParams* params)
{
    const Channels ch = st.channels;
    // A pigment's channel: its name in a palette (docs/pigments.md), else C, M, Y, P3 ...
    // (an AOV of a probe state, without parameters, has the same count of them).
    auto pigment_name = [&](int c) {
        const char* names[] = {"C", "M", "Y"};
        if (params && params->palette && c < int(params->palette->pigments.size()))
            return params->palette->pigments[size_t(c)].name;
        return c < 3 ? std::string(names[c]) : std::string("P").append(std::to_string(c));
    };
    auto pigments = [&](const std::vector<Plane>& planes, Aov a) {
        for (int c = 0; c < ch.pigments; ++c) {
            a.channels.push_back(pigment_name(c));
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
    if (name == "pigments") {  // each pigment, what settled and what its water carries
        Aov a{name, {}, {}, {}};
        for (int c = 0; c < ch.pigments; ++c)
            for (auto [what, planes] : {std::pair{".fixed", &st.px}, {".flow", &st.pf}, {".under", &st.under}})
                if (size_t(c) < planes->size()) {
                    a.channels.push_back(pigment_name(c) + what);
                    a.planes.push_back(&(*planes)[size_t(c)]);
                }
        return a;
    }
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

}  // namespace

Rendered render(const State& st, const InkParams& params)
{
    Rendered out = render_at_sites(st, params);
    if (st.carried)  // (the state may lag the screen: follow/lag.h)
        sites_to_screen(*st.carried, {&out.rgba[0], &out.rgba[1], &out.rgba[2], &out.rgba[3]});
    return out;
}

Aov aov(const State& st, const std::string& name, const InkParams* params)
{
    Aov a = aov_at_sites(st, name, params);
    if (st.carried && (st.carried->lag[0] != 0 || st.carried->lag[1] != 0))
        for (const Plane*& plane : a.planes) {  // the maps where the frame shows them
            auto shown = std::make_shared<Plane>(on_screen(*st.carried, *plane));
            a.owned.push_back(shown);
            plane = shown.get();
        }
    return a;
}

}  // namespace inkplay::sim
