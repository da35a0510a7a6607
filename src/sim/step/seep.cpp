#include "sim/math.h"
#include "sim/step/phases.h"

namespace inkplay::sim {

void seep(State& st, const InkParams& p, const std::array<Plane, 2>* velocity_field, Tile tile, TileBooks& books)
{
    const int nc = st.channels.count();
    const bool impose = velocity_field || p.initial_velocity[0] != 0.f || p.initial_velocity[1] != 0.f;
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* s = st.s.row(y);
        float* rho_row = st.rho.row(y);
        std::uint8_t* deposited = st.deposited.row(y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            float rho = rho_row[x];
            // Eq. 7: the fibres take what they have room for, at the paper's
            // receptivity (thesis 4.3.1): wet paper takes up only baseMask of the
            // standing water in a step.
            const float lambda = at_site(site_row(p.lambda_at, y), p.lambda, x);
            const float phi = clampf(s[x] * receptivity(lambda, p.base_mask, rho), 0.f, p.pi - rho);
            if (phi > 0.f) {
                // Eq. 8, with the rho before seeping.
                for (int c = 0; c < nc; ++c) {
                    float& pf = st.pf[c].row(y)[x];
                    pf = (pf * rho + st.ps[c].row(y)[x] * phi) / (rho + phi);
                }
                s[x] -= phi;
                // Added in equilibrium-at-rest proportions: momentum is unchanged.
                for (int i = 0; i < d2q9::q; ++i)
                    st.f[i].row(y)[x] += d2q9::w[i] * phi;
                rho += phi;
            }
            if (deposited[x]) {
                // Thesis 4.3.1: the frame's velocity is imposed on the sites it wetted,
                // after seeping so that the water that just arrived carries it.
                if (impose && rho > 0.f) {
                    const float scale = at_site(site_row(p.speed_scale_at, y), p.speed_scale, x);  // (art direction)
                    float ux = (velocity_field ? (*velocity_field)[0].row(y)[x] : p.initial_velocity[0]) / scale;
                    float uy = (velocity_field ? (*velocity_field)[1].row(y)[x] : p.initial_velocity[1]) / scale;
                    clamp_speed(ux, uy, kMaxLatticeSpeed);
                    const float rho0_psi = p.rho0 * smoothstep(0.f, p.alpha, rho);
                    for (int i = 0; i < d2q9::q; ++i)
                        st.f[i].row(y)[x] = equilibrium(i, rho, rho0_psi, ux, uy);
                }
                deposited[x] = 0;
            }
            rho_row[x] = rho;
            st.rho_prev.row(y)[x] = rho;
            if (s[x] != 0.f)
                books.water = true;  // the surface still feeds this tile
        }
    }
}

}  // namespace inkplay::sim
