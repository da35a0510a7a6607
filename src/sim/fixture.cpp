#include "sim/math.h"
#include "sim/palette_fit.h"
#include "sim/pigment_exchange.h"
#include "sim/phases.h"

#include <algorithm>

namespace inkplay::sim {

float fixture_rate(float rho_prev, float rho, float glue, float evaporated, const InkParams& p)
{
    return fixture_rate(rho_prev, rho, glue, evaporated, p.mu, p.xi, p.eta);
}

float fixture_rate(float rho_prev, float rho, float glue, float evaporated, float mu, float xi, float eta)
{
    // MoXi's fixture procedure: the fraction of water that left this step...
    const float loss = std::max(rho_prev - rho, 0.f);
    float F = rho_prev > 0.f ? loss / rho_prev : 0.f;
    // ...settles its pigment, faster in shallow water and with more glue...
    const float mu_star = clampf(mu + xi * glue, 0.f, 1.f);
    F = std::max(F * (1.f - smoothstep(0.f, mu_star, rho)), eta);
    // ...and a film that lost more water to the air this step than it kept is drying
    // out: the pigment of the excess settles (the suspended concentration, which
    // rises as water evaporates and leaves its pigment, at most doubles in a step).
    F = std::max(F, (evaporated - rho) / (rho + evaporated));
    // ...and everything once the site is dry.
    if (!(rho > 0.f))
        F = 1.f;
    return std::min(F, 1.f);
}

void fixture(State& st, const InkParams& p, Tile tile)
{
    const int nc = st.channels.count();
    const int alpha = st.channels.alpha();
    ExchangeRates rates[Palette::kMaxPigments];
    const int exchanged = exchange_rates(p, rates);
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho = st.rho.row(y);
        const float* rho_prev = st.rho_prev.row(y);
        const float* evaporated = st.evaporated.row(y);
        float* h = st.h.row(y);
        const float *mu = site_row(p.mu_at, y), *xi = site_row(p.xi_at, y), *eta = site_row(p.eta_at, y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            if (!(rho_prev[x] > 0.f) && !(rho[x] > 0.f))
                continue;  // never wet this step: nothing in the flow layer
            const float F = fixture_rate(rho_prev[x], rho[x], st.pf[st.channels.glue()].row(y)[x], evaporated[x],
                                         at_site(mu, p.mu, x), at_site(xi, p.xi, x), at_site(eta, p.eta, x));
            // Pigment is conserved: the water that evaporated here this step left its
            // pigment at the site, so the pigment in play is the advected
            // concentration times the water that is here plus the water that went to
            // the air. F of it settles; the rest stays suspended in the water left.
            // (pf is a concentration, px and h are amounts: concentration x water.)
            const float water = rho[x] + evaporated[x];
            const float keep = rho[x] > 0.f ? (1.f - F) * water / rho[x] : 0.f;
            float fixed = 0.f;
            for (int c = 0; c < nc; ++c) {
                float& pf = st.pf[c].row(y)[x];
                const float settled = F * pf * water;
                st.px[c].row(y)[x] += settled;
                pf *= keep;
                if (c != alpha)
                    fixed += settled;  // h counts matter (pigment, glue), not coverage
            }
            h[x] += fixed;
            if (exchanged) {
                float& dried = st.dried.row(y)[x];
                const bool fold = rho[x] > 0.f && dried != 0.f;
                const ExchangeSite site = exchange_site(fold, rho[x], st.relief.row(y)[x]);
                for (int c = 0; c < exchanged; ++c)
                    exchange_pigment(site, rates[c], st.pf[c].row(y)[x], st.px[c].row(y)[x], st.under[c].row(y)[x],
                                     h[x]);
                dried = dried_after(true, rho[x], dried);
            }
            // MoXi's boundary trimming remembers how much water reached each site.
            float& trim = st.rho_trim.row(y)[x];
            trim = std::max(trim, rho[x]);
        }
    }
}

}  // namespace inkplay::sim
