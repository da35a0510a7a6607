#include "sim/step/fast/kernels.h"
#include "sim/step/fast/lattice_terms.h"
#include "sim/math.h"

#include <algorithm>
#include <utility>

namespace inkplay::sim::fast {

namespace {

constexpr int kBlock = 256;  // sites per pass: phi stays in L1 between the passes

/// Eq. 7-8's water for the distributions of n sites from x0 of row y: each f_i gains
/// w_i phi (at rest: momentum unchanged). With `impose` (thesis 4.3.1, = sim::seep's
/// imposition, as selects), a site the deposit wetted that holds water after seeping
/// is set instead to the equilibrium of that rho at the frame's velocity,
/// `velocity(j)` (scaled units). One pass over the nine planes for both. Directed:
/// speedScale per site from `scale` (the row from x0; art direction).
template <bool impose, bool Directed, typename Velocity, int... I>
[[gnu::always_inline]] inline void seep_lattice(State& st, const InkParams& p, int y, int x0, int n, const float* phi,
                                                Velocity&& velocity, const float* scale,
                                                std::integer_sequence<int, I...>)
{
    const float* rho = st.rho.row(y) + x0;
    const std::uint8_t* deposited = st.deposited.row(y) + x0;
    float* const f[d2q9::q] = {(st.f[I].row(y) + x0)...};
    const float speed_scale = p.speed_scale, alpha = p.alpha, rho0 = p.rho0, limit = kMaxLatticeSpeed;
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const bool seeps = phi[j] > 0.f;
        const float seeped[d2q9::q] = {select(seeps, f[I][j] + d2q9::w[I] * phi[j], f[I][j])...};
        if constexpr (!impose) {
            ((f[I][j] = seeped[I]), ...);
        } else {
            const float r = select(seeps, rho[j] + phi[j], rho[j]);  // the rho after seeping
            const bool on = (deposited[j] != 0) & (r > 0.f);
            float ux, uy;
            velocity(j, ux, uy);
            const float s = Directed ? scale[j] : speed_scale;
            ux /= s;
            uy /= s;
            clamp_speed_branch_free(ux, uy, limit);
            const float rho0_psi = rho0 * smoothstep_from_zero(alpha, r);
            ((f[I][j] = select(on, equilibrium<I>(r, rho0_psi, ux, uy), seeped[I])), ...);
        }
    }
}

}  // namespace

INKPLAY_VECTOR_CLONES
void seep(State& st, const InkParams& p, const std::array<Plane, 2>* velocity, bool impose, Tile tile,
          TileBooks& books)
{
    const int nc = st.channels.count();
    const float pi = p.pi;
    float phi[kBlock];
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* s = st.s.row(y);
        float* rho = st.rho.row(y);
        std::uint8_t* deposited = st.deposited.row(y);
        bool water = false;
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            int seeping = 0;
            if (const float* lambda = site_row(p.lambda_at, y)) {  // directed (art direction)
                for (int j = 0; j < n; ++j) {
                    phi[j] = clampf(s[b0 + j] * receptivity(lambda[b0 + j], p.base_mask, rho[b0 + j]), 0.f,
                                    pi - rho[b0 + j]);
                    seeping |= phi[j] > 0.f;
                }
            } else {
                for (int j = 0; j < n; ++j) {  // eq. 7 at the receptivity (= sim::seep)
                    phi[j] = clampf(s[b0 + j] * receptivity(p, rho[b0 + j]), 0.f, pi - rho[b0 + j]);
                    seeping |= phi[j] > 0.f;
                }
            }
            // Once the surface has seeped, most blocks have nothing to add: their
            // pigment and distributions are left untouched (the selects below would
            // rewrite the same bits) and never leave memory.
            for (int c = 0; c < nc && seeping; ++c) {  // eq. 8, with the rho before seeping
                float* pf = st.pf[c].row(y) + b0;
                const float* ps = st.ps[c].row(y) + b0;
                const float* r = rho + b0;
#pragma GCC ivdep
                for (int j = 0; j < n; ++j) {
                    const float mixed = (pf[j] * r[j] + ps[j] * phi[j]) / (r[j] + phi[j]);
                    pf[j] = select(phi[j] > 0.f, mixed, pf[j]);
                }
            }
            int any_deposited = 0;
            for (int j = 0; j < n; ++j)
                any_deposited |= deposited[b0 + j];
            // The velocity after seeping, so that the water that just arrived carries it.
            const auto lattice = std::make_integer_sequence<int, d2q9::q>();
            const float* scale = site_row(p.speed_scale_at, y);
            auto impose_with = [&](auto&& v) __attribute__((always_inline)) {
                if (scale)
                    seep_lattice<true, true>(st, p, y, b0, n, phi, v, scale + b0, lattice);
                else
                    seep_lattice<true, false>(st, p, y, b0, n, phi, v, nullptr, lattice);
            };
            if (impose && any_deposited) {
                if (velocity) {  // the frame's field
                    const float* vx = (*velocity)[0].row(y) + b0;
                    const float* vy = (*velocity)[1].row(y) + b0;
                    auto field = [&](int j, float& ux, float& uy) __attribute__((always_inline)) {
                        ux = vx[j];
                        uy = vy[j];
                    };
                    impose_with(field);
                } else {  // initialVelocity
                    const float vx = p.initial_velocity[0], vy = p.initial_velocity[1];
                    auto uniform = [&](int, float& ux, float& uy) __attribute__((always_inline)) {
                        ux = vx;
                        uy = vy;
                    };
                    impose_with(uniform);
                }
            } else if (seeping) {
                seep_lattice<false, false>(st, p, y, b0, n, phi, [](int, float&, float&) {}, nullptr, lattice);
            }
            if (seeping) {  // (a loop condition of its own would keep the loop scalar)
#pragma GCC ivdep
                for (int j = 0; j < n; ++j) {
                    const int x = b0 + j;
                    const bool seeps = phi[j] > 0.f;
                    s[x] = select(seeps, s[x] - phi[j], s[x]);
                    rho[x] = select(seeps, rho[x] + phi[j], rho[x]);
                }
            }
            int wet_surface = 0;
#pragma GCC ivdep
            for (int j = 0; j < n; ++j) {
                const int x = b0 + j;
                deposited[x] = 0;
                wet_surface |= s[x] != 0.f;
            }
            water |= wet_surface != 0;
        }
        books.water |= water;
    }
}

}  // namespace inkplay::sim::fast
