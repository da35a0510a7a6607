#include "sim/math.h"
#include "sim/step/phases.h"

#include <algorithm>

namespace inkplay::sim {

void blocking(State& st, const InkParams& p, Tile tile)
{
    const int glue = st.channels.glue();
    const float sqrt2 = 1.41421356f;
    // Rho of the i-th neighbour, 0 outside a closed canvas.
    auto rho_at = [&](int x, int y, int i, int& nx, int& ny) {
        return neighbour(st, x, y, d2q9::ex[i], d2q9::ey[i], nx, ny) ? st.rho.row(ny)[nx] : 0.f;
    };
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho = st.rho.row(y);
        const float* G = st.grain.row(y);
        const float* A = st.alum.row(y);
        const float* P = st.pinning.row(y);
        const float* h = st.h.row(y);
        const float* g = st.pf[glue].row(y);
        float* kappa = st.kappa.row(y);
        std::uint8_t* pinned = st.pinned.row(y);
        const float* k_rows[5];  // (art direction: a weight per site where directed)
        for (int i = 0; i < 5; ++i)
            k_rows[i] = site_row(p.k_at[i], y);
        const float* q1_row = site_row(p.q1_at, y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            bool pin = false;
            if (!(rho[x] > 0.f)) {
                // Eq. 13. A dry site has no glue of its own: the glue that decides its
                // pinning is that of the water arriving, the most glue of its wet
                // neighbours (MoXi leaves this open).
                float arriving_glue = 0.f;
                int nx, ny;
                for (int i = 1; i < d2q9::q; ++i) {
                    if (rho_at(x, y, i, nx, ny) > 0.f)
                        arriving_glue = std::max(arriving_glue, st.pf[glue].row(ny)[nx]);
                }
                const float sigma = at_site(q1_row, p.q[0], x) + p.q[1] * h[x]
                                    + p.q[2] * lerpf(G[x], P[x], smoothstep(0.f, p.theta, arriving_glue));
                pin = true;
                for (int i = 1; i < d2q9::q && pin; ++i) {
                    const float limit = i <= 4 ? sigma : sqrt2 * sigma;
                    pin = rho_at(x, y, i, nx, ny) < limit;
                }
            }
            pinned[x] = pin;
            // Eq. 10; a pinning site blocks all its links (thesis 4.4.6).
            float k[5];
            for (int i = 0; i < 5; ++i)
                k[i] = at_site(k_rows[i], p.k[i], x);
            kappa[x] = pin ? p.pinning_kappa : k[0] + k[1] * G[x] + k[2] * A[x] + k[3] * std::min(g[x], 1.f) + k[4] * h[x];
        }
    }
}

}  // namespace inkplay::sim
