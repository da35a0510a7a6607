#include "sim/pigment_exchange.h"

#include "sim/palette_fit.h"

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
        out[n++] = {settle, settle / staining, pigment.granularity, p.lift_share / staining};
    }
    return n;
}

}  // namespace inkplay::sim
