#pragma once
/// \file pigment_exchange.h
/// A palette's pigments settle and lift while the paper is wet, by their density,
/// granularity and staining (Curtis et al. 1997 §4.5 on top of MoXi's fixture;
/// docs/pigments.md). One site's rule, inlined by both fixtures (the plain phase and
/// the fast kernels), so that the two paths give the same bits.

#include "sim/math.h"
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

/// One site's pigments after the fixture, each: pf its concentration in the water rho, px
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
/// The rule in two parts: exchange_site what the site's pigments share, then
/// exchange_pigment for each.
/// What every pigment of a site shares in exchange_pigment: computed once per site (and
/// held in registers by the fast kernels, which otherwise reload it after each
/// pigment's stores).
struct ExchangeSite {
    bool wet, fold;
    float height;
    float water, per_water;  ///< rho where wet (1 where dry), and its reciprocal
    float film;              ///< min(water / kLiftingWater, 1): a thin film lifts less
};

[[gnu::always_inline]] inline ExchangeSite exchange_site(bool fold, float rho, float height)
{
    ExchangeSite s;
    s.wet = rho > 0.f;
    s.fold = fold;
    s.height = height;
    s.water = select(s.wet, rho, 1.f);
    s.per_water = 1.f / s.water;
    const float film = s.water * (1.f / kLiftingWater);
    s.film = film < 1.f ? film : 1.f;
    return s;
}

[[gnu::always_inline]] inline void exchange_pigment(const ExchangeSite& s, const ExchangeRates& r, float& pf,
                                                    float& px, float& under, float& h)
{
    const float top = select(s.fold, 0.f, px), below = select(s.fold, under + px, under);
    const float suspended = pf * s.water;
    const float settle = r.settle * (1.f - s.height * r.granularity);
    const float lift = r.lift * (1.f + (s.height - 1.f) * r.granularity);
    const float lifting = (lift < 1.f ? lift : 1.f) * s.film;
    const float down = (settle < 1.f ? settle : 1.f) * suspended;
    const float rewet = r.rewet_lift * (1.f + (s.height - 1.f) * r.granularity);
    const float up = lifting * top, up_under = select(s.fold, (rewet < 1.f ? rewet : 1.f) * below, 0.f);
    const float moved = down - up - up_under;  // onto the paper, net
    const float fixed_after = top + (down - up), under_after = below - up_under;
    const float flow_after = (suspended - moved) * s.per_water, h_after = h + moved;
    // (selects, not `wet ? a : b` stores: those the vectoriser makes masked stores)
    px = select(s.wet, fixed_after, px);
    under = select(s.wet, under_after, under);
    pf = select(s.wet, flow_after, pf);
    h = select(s.wet, h_after > 0.f ? h_after : 0.f, h);  // h counts the settled matter
}

/// The site's `dried` flag after its step: set where it held water at the step's start
/// (`active`) and is dry now, cleared where it is wet.
[[gnu::always_inline]] inline float dried_after(bool active, float rho, float dried)
{
    return select(rho > 0.f, 0.f, select(active, 1.f, dried));
}

}  // namespace inkplay::sim
