#include "sim/palette_fit.h"
#include "sim/phases.h"

#include <algorithm>

namespace inkplay::sim {

namespace {
/// The water (lattice density) above which a site lifts pigment at its full rate: about
/// what paper soaked by a stamp holds (pi = 1 fills the fibres).
constexpr float kLiftingWater = 0.5f;
}  // namespace

bool exchanges_pigment(const InkParams& p)
{
    return p.palette && p.pigment_rate > 0.f;
}

void pigment_exchange(State& st, const InkParams& p, Tile tile)
{
    // Curtis et al. 1997 §4.5 on top of MoXi's fixture (docs/pigments.md): while a site
    // is wet, each pigment settles out of its water at density x (1 - h granularity)
    // and is lifted off the paper at density x (1 + (h - 1) granularity) / staining,
    // h the paper's height: granulating pigments collect in the valleys, and staining
    // ones stay put when the paper is wetted again. pigmentRate scales both to the
    // model's steps (Curtis' rates are per step of his coarser solver).
    const Palette& palette = *p.palette;
    for (int c = 0; c < st.channels.pigments; ++c) {
        const Pigment& pigment = palette.pigments[size_t(c)];
        const float rate = p.pigment_rate * pigment.density, gamma = pigment.granularity;
        const float lift_rate = rate / std::max(pigment.staining, 1e-6f);
        for (int y = tile.y0; y < tile.y1; ++y) {
            const float* rho = st.rho.row(y);
            const float* height = st.relief.row(y);
            float* pf = st.pf[size_t(c)].row(y);
            float* px = st.px[size_t(c)].row(y);
            float* h = st.h.row(y);
            for (int x = tile.x0; x < tile.x1; ++x) {
                if (!(rho[x] > 0.f))
                    continue;  // dry: the fixture holds everything
                const float suspended = pf[x] * rho[x];
                const float down = std::min(rate * (1.f - height[x] * gamma), 1.f) * suspended;
                // Lifting needs water to lift into: a thin film takes up in proportion
                // (else a drying film would hold concentrations that advection, which
                // moves concentrations, spreads as far more pigment than there is).
                const float wet = std::min(rho[x] * (1.f / kLiftingWater), 1.f);
                const float up = std::min(lift_rate * (1.f + (height[x] - 1.f) * gamma), 1.f) * wet * px[x];
                px[x] += down - up;
                pf[x] = (suspended - down + up) / rho[x];
                h[x] = std::max(h[x] + down - up, 0.f);  // h counts the settled matter
            }
        }
    }
}

}  // namespace inkplay::sim
