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

/// One pigment's rates per step as lines in the paper's height h: rate(h) = at_zero +
/// h x per_height. Settling: pigmentRate x density x (1 - h granularity); lifting: that
/// / staining x (1 + (h - 1) granularity); lifting when water wets a dried wash again:
/// liftShare / staining x (1 + (h - 1) granularity). (Granularity 0: the rate itself,
/// bit for bit.)
struct ExchangeRates {
    float settle_at_zero = 0.f, settle_per_height = 0.f;
    float lift_at_zero = 0.f, lift_per_height = 0.f;
    float rewet_at_zero = 0.f, rewet_per_height = 0.f;
};

/// The rates of a shot's pigments into `out` (Palette::kMaxPigments of them); the count,
/// 0 without a palette.
int exchange_rates(const InkParams& p, ExchangeRates* out);

/// The water (lattice density) above which a site lifts pigment at its full rate: about
/// what paper soaked by a stamp holds (pi = 1 fills the fibres).
inline constexpr float kLiftingWater = 0.5f;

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
    s.fold = fold;  // (only ever where wet)
    s.height = height;
    s.water = select(s.wet, rho, 1.f);
    s.per_water = 1.f / s.water;
    const float film = s.water * (1.f / kLiftingWater);
    s.film = film < 1.f ? film : 1.f;
    return s;
}

/// One site's pigments after the fixture, each: pf its concentration in the water rho, px
/// what settled from the present (or last) wash, `under` the washes before it (glazing),
/// h the settled matter, `height` the paper's. `fold`: the site's wash had dried and it is
/// wet again: px joins the layer under, and the new wash settles over it (a third wash
/// folds the second into the first: all but the last are one layer). Where the site is
/// wet, it then settles min(settle(height), 1) of the pigment in the water, and lifts
/// min(lift(height), 1) x min(rho / kLiftingWater, 1) of what settled in this wash:
/// granulating pigment collects in the valleys. The layer under is lifted once, when
/// the water comes back: min(rewet(height), 1) of it (the part that did not stain); the
/// rest stays under, so a glaze keeps its layers however long the new wash stays wet. (A
/// thin film lifts in proportion to its water: a drying film holding what it lifted
/// would hold concentrations that advection, which moves concentrations, would spread
/// as far more pigment than there is.) A dry site is left as it is: its rates are 0 and
/// its water 1, so every value comes back exactly (h >= 0 always), with no select per
/// value (the fast kernels run every site of a row through it). The rule in two parts:
/// exchange_site what the site's pigments share, then exchange_pigment for each.
[[gnu::always_inline]] inline void exchange_pigment(const ExchangeSite& s, const ExchangeRates& r, float& pf,
                                                    float& px, float& under, float& h)
{
    const float top = keep_if(!s.fold, px), below = under + keep_if(s.fold, px);
    const float suspended = pf * s.water;
    const float settle = r.settle_at_zero + s.height * r.settle_per_height;
    const float lift = r.lift_at_zero + s.height * r.lift_per_height;
    const float rewet = r.rewet_at_zero + s.height * r.rewet_per_height;
    const float down = keep_if(s.wet, settle < 1.f ? settle : 1.f) * suspended;
    const float up = keep_if(s.wet, (lift < 1.f ? lift : 1.f) * s.film) * top;
    const float up_under = keep_if(s.fold, (rewet < 1.f ? rewet : 1.f) * below);
    const float moved = down - up - up_under;  // onto the paper, net
    const float h_after = h + moved;
    px = top + (down - up);
    under = below - up_under;
    pf = (suspended - moved) * s.per_water;
    h = h_after > 0.f ? h_after : 0.f;  // h counts the settled matter
}

/// The site's `dried` flag after its step: set where it held water at the step's start
/// (`active`) and is dry now, cleared where it is wet.
[[gnu::always_inline]] inline float dried_after(bool active, float rho, float dried)
{
    return select(rho > 0.f, 0.f, select(active, 1.f, dried));
}

}  // namespace inkplay::sim
