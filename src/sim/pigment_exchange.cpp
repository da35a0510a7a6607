#include "sim/pigment_exchange.h"

#include "sim/palette_fit.h"

#include <algorithm>

namespace inkplay::sim {

int exchange_rates(const InkParams& p, ExchangeRates* out)
{
    if (!p.palette || !(p.pigment_rate > 0.f))
        return 0;
    int n = 0;
    for (const Pigment& pigment : p.palette->pigments) {
        const float settle = p.pigment_rate * pigment.density;
        out[n++] = {settle, settle / std::max(pigment.staining, 1e-6f), pigment.granularity};
    }
    return n;
}

}  // namespace inkplay::sim
