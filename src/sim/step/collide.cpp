#include "sim/math.h"
#include "sim/step/phases.h"

#include <algorithm>

namespace inkplay::sim {

void collide(State& st, const InkParams& p, Tile tile)
{
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho_row = st.rho.row(y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            const float rho = rho_row[x];
            if (!(rho > 0.f))
                continue;  // a dry site has nothing to relax
            float f[d2q9::q];
            float mx = 0.f, my = 0.f;
            for (int i = 0; i < d2q9::q; ++i) {
                f[i] = st.f[i].row(y)[x];
                mx += float(d2q9::ex[i]) * f[i];
                my += float(d2q9::ey[i]) * f[i];
            }
            // Eq. 4 with He-Luo's 1/rho0, never 1/rho: dry-ish sites stay bounded.
            float ux = mx / p.rho0, uy = my / p.rho0;
            clamp_speed(ux, uy, kMaxLatticeSpeed);
            // Eq. 12: advection fades out as the site runs dry.
            const float psi = smoothstep(0.f, p.alpha, rho);
            const float rho0_psi = p.rho0 * psi;
            // Over-relaxation (omega > 1) of a nearly empty site overshoots into
            // negative f that streams on as negative water; the thesis is silent, so
            // relaxation fades to at most 1 as psi does. Sites with rho >= alpha relax
            // with omega exactly, so the viscosity of the wet bulk is unchanged.
            const float wet_omega = at_site(site_row(p.omega_at, y), p.omega, x);  // (art direction)
            const float omega = lerpf(std::min(wet_omega, 1.f), wet_omega, psi);
            for (int i = 0; i < d2q9::q; ++i)  // eq. 1, BGK
                st.f[i].row(y)[x] = (1.f - omega) * f[i] + omega * equilibrium(i, rho, rho0_psi, ux, uy);
        }
    }
}

}  // namespace inkplay::sim
