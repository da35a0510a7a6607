#include "sim/step/fast/kernels.h"
#include "sim/step/fast/lattice_terms.h"
#include "sim/math.h"

#include <algorithm>
#include <utility>

namespace inkplay::sim::fast {

namespace {

/// One row segment; the nine directions unrolled by the fold expressions (the sums
/// keep sim::collide's order, i = 0 .. 8, without their zero terms: lattice_terms.h)
/// so that the site loop has no inner loop.
/// Directed: omega per site from `omega_row` (art direction), its dry end min(omega, 1)
/// as sim::collide has it.
template <bool Directed, int... I>
[[gnu::always_inline]] inline void collide_row(float* const* rows, const float* rho_row, int x0, int x1, float rho0,
                                               float alpha, float omega_dry, float omega_wet, const float* omega_row,
                                               std::integer_sequence<int, I...>)
{
    const float limit = kMaxLatticeSpeed;
    float* const f[d2q9::q] = {rows[I]...};  // locals: the loop need not reload them
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
        const float rho = rho_row[x];
        const float fi[d2q9::q] = {f[I][x]...};
        float mx, my;
        momentum(fi, mx, my, std::integer_sequence<int, I...>());
        float ux = mx / rho0, uy = my / rho0;
        clamp_speed_branch_free(ux, uy, limit);
        const float psi = smoothstep_from_zero(alpha, rho);
        const float rho0_psi = rho0 * psi;
        const float wet_end = Directed ? omega_row[x] : omega_wet;
        const float dry_end = Directed ? std::min(wet_end, 1.f) : omega_dry;
        const float omega = lerpf(dry_end, wet_end, psi);
        const bool wet = rho > 0.f;
        const float relaxed[d2q9::q] = {
            ((1.f - omega) * fi[I] + omega * equilibrium<I>(rho, rho0_psi, ux, uy))...};
        ((f[I][x] = select(wet, relaxed[I], fi[I])), ...);
    }
}

}  // namespace

INKPLAY_VECTOR_CLONES
void collide(State& st, const InkParams& p, Tile tile)
{
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* f[d2q9::q];
        for (int i = 0; i < d2q9::q; ++i)
            f[i] = st.f[i].row(y);
        if (p.omega_at)
            collide_row<true>(f, st.rho.row(y), tile.x0, tile.x1, p.rho0, p.alpha, 0.f, 0.f, p.omega_at->row(y),
                              std::make_integer_sequence<int, d2q9::q>());
        else
            collide_row<false>(f, st.rho.row(y), tile.x0, tile.x1, p.rho0, p.alpha, std::min(p.omega, 1.f), p.omega,
                               nullptr, std::make_integer_sequence<int, d2q9::q>());
    }
}

}  // namespace inkplay::sim::fast
