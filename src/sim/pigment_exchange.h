#pragma once
/// \file pigment_exchange.h
/// A palette's pigments settle and lift while the paper is wet, by their density,
/// granularity and staining (Curtis et al. 1997 §4.5 on top of MoXi's fixture;
/// docs/pigments.md). One site's rule, inlined by both fixtures (the plain phase and
/// the fast kernels), so that the two paths give the same bits.

#include "sim/params.h"

#include <cstdint>

namespace inkplay::sim {

/// One pigment's rates per step: pigmentRate x density (settling) and that / staining
/// (lifting), and its granularity.
struct ExchangeRates {
    float settle = 0.f, lift = 0.f, granularity = 0.f;
    float rewet_lift = 0.f;  ///< liftShare / staining: the share of a dried wash water lifts when it wets it again
};

/// The rates of a shot's pigments into `out` (Palette::kMaxPigments of them); the count,
/// 0 without a palette.
int exchange_rates(const InkParams& p, ExchangeRates* out);

/// The water (lattice density) above which a site lifts pigment at its full rate: about
/// what paper soaked by a stamp holds (pi = 1 fills the fibres).
inline constexpr float kLiftingWater = 0.5f;

/// One pigment at one site after the fixture: pf its concentration in the water rho, px
/// what settled from the present (or last) wash, `under` the washes before it (glazing),
/// h the settled matter, `height` the paper's. `fold`: the site's wash had dried and it is
/// wet again: px joins the layer under, and the new wash settles over it (a third wash
/// folds the second into the first: all but the last are one layer). Where the site is
/// wet, it then settles min(settle (1 - height granularity), 1) of the pigment in the
/// water, and lifts min(lift (1 + (height - 1) granularity), 1) x min(rho /
/// kLiftingWater, 1) of what settled in this wash: granulating pigment collects in the
/// valleys. The layer under is lifted once, when the water comes back: min(rewet_lift
/// (1 + (height - 1) granularity), 1) of it (the part that did not stain); the rest stays
/// under, so a glaze keeps its layers however long the new wash stays wet. (A thin film lifts in proportion to
/// its water: a drying film holding what it lifted would hold concentrations that
/// advection, which moves concentrations, would spread as far more pigment than there
/// is.) A dry site is left as it is. Branch-free: both sides computed, then selected.
[[gnu::always_inline]] inline void exchange_site(bool fold, float rho, float height, const ExchangeRates& r,
                                                 float& pf, float& px, float& under, float& h)
{
    const bool wet = rho > 0.f;
    const float top = fold ? 0.f : px, below = fold ? under + px : under;
    const float water = wet ? rho : 1.f;
    const float suspended = pf * water;
    const float settle = r.settle * (1.f - height * r.granularity);
    const float lift = r.lift * (1.f + (height - 1.f) * r.granularity);
    const float film = water * (1.f / kLiftingWater);
    const float lifting = (lift < 1.f ? lift : 1.f) * (film < 1.f ? film : 1.f);
    const float down = (settle < 1.f ? settle : 1.f) * suspended;
    const float rewet = r.rewet_lift * (1.f + (height - 1.f) * r.granularity);
    const float up = lifting * top, up_under = fold ? (rewet < 1.f ? rewet : 1.f) * below : 0.f;
    const float moved = down - up - up_under;  // onto the paper, net
    // (x 1/water: the reciprocal is the same for every pigment of the site, computed once)
    const float fixed_after = top + (down - up), under_after = below - up_under;
    const float flow_after = (suspended - moved) * (1.f / water), h_after = h + moved;
    px = wet ? fixed_after : px;
    under = wet ? under_after : under;
    pf = wet ? flow_after : pf;
    h = wet ? (h_after > 0.f ? h_after : 0.f) : h;  // h counts the settled matter
}

/// The site's `dried` flag after its step: set where it held water at the step's start
/// (`active`) and is dry now, cleared where it is wet.
[[gnu::always_inline]] inline float dried_after(bool active, float rho, float dried)
{
    return rho > 0.f ? 0.f : active ? 1.f : dried;
}

}  // namespace inkplay::sim
