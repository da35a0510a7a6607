#include "sim/step/phases.h"

namespace inkplay::sim {

float fixture_rate(float rho_prev, float rho, float glue, float evaporated, const InkParams& p)
{
    return fixture_rate(rho_prev, rho, glue, evaporated, p.mu, p.xi, p.eta);
}

}  // namespace inkplay::sim
