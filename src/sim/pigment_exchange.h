#pragma once
/// \file pigment_exchange.h
/// A palette's pigments settle and lift while the paper is wet, by their density,
/// granularity and staining (Curtis et al. 1997 §4.5 on top of MoXi's fixture;
/// docs/pigments.md). One site's rule, inlined by both fixtures (the plain phase and
/// the fast kernels), so that the two paths give the same bits.

#include "sim/params.h"

namespace inkplay::sim {

/// One pigment's rates per step: pigmentRate x density (settling) and that / staining
/// (lifting), and its granularity.
struct ExchangeRates {
    float settle = 0.f, lift = 0.f, granularity = 0.f;
};

/// The rates of a shot's pigments into `out` (Palette::kMaxPigments of them); the count,
/// 0 when there is nothing to exchange (no palette, pigmentRate 0).
int exchange_rates(const InkParams& p, ExchangeRates* out);

/// The water (lattice density) above which a site lifts pigment at its full rate: about
/// what paper soaked by a stamp holds (pi = 1 fills the fibres).
inline constexpr float kLiftingWater = 0.5f;

/// One pigment at one site after the fixture: pf its concentration in the water rho, px
/// its settled amount, h the settled matter, `height` the paper's. Where the site is wet
/// it settles min(settle (1 - height granularity), 1) of the pigment in the water and
/// lifts min(lift (1 + (height - 1) granularity), 1) x min(rho / kLiftingWater, 1) of
/// the settled: granulating pigment collects in the valleys, staining pigment stays.
/// (A thin film lifts in proportion to its water: a drying film holding what it lifted
/// would hold concentrations that advection, which moves concentrations, would spread
/// as far more pigment than there is.) Branch-free: both sides computed, then selected.
[[gnu::always_inline]] inline void exchange_site(float rho, float height, const ExchangeRates& r, float& pf,
                                                 float& px, float& h)
{
    const bool wet = rho > 0.f;  // dry: the fixture holds everything
    const float water = wet ? rho : 1.f;
    const float suspended = pf * water;
    const float settle = r.settle * (1.f - height * r.granularity);
    const float lift = r.lift * (1.f + (height - 1.f) * r.granularity);
    const float film = water * (1.f / kLiftingWater);
    const float down = (settle < 1.f ? settle : 1.f) * suspended;
    const float up = (lift < 1.f ? lift : 1.f) * (film < 1.f ? film : 1.f) * px;
    const float settled = down - up;
    // (x 1/water: the reciprocal is the same for every pigment of the site, computed once)
    const float fixed_after = px + settled, flow_after = (suspended - settled) * (1.f / water);
    const float h_after = h + settled;
    px = wet ? fixed_after : px;
    pf = wet ? flow_after : pf;
    h = wet ? (h_after > 0.f ? h_after : 0.f) : h;  // h counts the settled matter
}

}  // namespace inkplay::sim
