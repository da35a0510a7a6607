#include "sim/math.h"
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

}  // namespace inkplay::sim
