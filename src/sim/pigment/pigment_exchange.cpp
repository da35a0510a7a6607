#include "sim/pigment/pigment_exchange.h"

#include "sim/pigment/palette_fit.h"

#include <algorithm>

namespace inkplay::sim {

int exchange_rates(const InkParams& p, ExchangeRates* out)
{
    if (!p.palette)
        return 0;  // (with pigmentRate 0 the washes still glaze: the rates are 0)
    int n = 0;
    for (const Pigment& pigment : p.palette->pigments) {
        const float settle = p.pigment_rate * pigment.density;
        const float staining = std::max(pigment.staining, 1e-6f);
        const float lift = settle / staining, rewet = p.lift_share / staining, g = pigment.granularity;
        // (1 + (h - 1) g) = (1 - g) + h g
        out[n++] = {settle, -settle * g, lift * (1.f - g), lift * g, rewet * (1.f - g), rewet * g};
    }
    return n;
}

}  // namespace inkplay::sim
