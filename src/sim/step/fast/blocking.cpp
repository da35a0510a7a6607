#include "sim/step/fast/kernels.h"
#include "sim/math.h"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace inkplay::sim::fast {

namespace {

/// f(i) for the neighbours i = 1 .. 8, each i a compile-time constant.
template <typename F> [[gnu::always_inline]] inline void each_neighbour(F&& f)
{
    unrolled<d2q9::q - 1>([&](auto k) __attribute__((always_inline)) {
        f(std::integral_constant<int, decltype(k)::value + 1>{});
    });
}

/// sim::blocking for the sites x0 <= x < x1 of an interior row (its eight neighbours
/// all on the canvas, no wrap): every site computed as if dry, kept by a select, the
/// neighbours' rows read at +-1 offsets.
/// Directed: k1 .. k5 and q1 per site (art direction), each from its plane's row or
/// from the row of its value (InkParams::blocking_rows).
template <bool Directed>
[[gnu::always_inline]] inline void blocking_row(State& st, const InkParams& p, int y, int x0, int x1)
{
    const int glue = st.channels.glue();
    const float sqrt2 = 1.41421356f;
    const float q0 = p.q[0], q1 = p.q[1], q2 = p.q[2], theta = p.theta, pinning_kappa = p.pinning_kappa;
    const float k0 = p.k[0], k1 = p.k[1], k2 = p.k[2], k3 = p.k[3], k4 = p.k[4];
    const float* w[6] = {};  // k1 .. k5, q1 at this row
    for (int i = 0; Directed && i < 6; ++i) {
        const Plane* plane = i < 5 ? p.k_at[i] : p.q1_at;
        w[i] = plane ? plane->row(y) : p.blocking_rows + size_t(i) * size_t(st.width());
    }
    const float* rho_above = st.rho.row(y - 1);
    const float* rho = st.rho.row(y);
    const float* rho_below = st.rho.row(y + 1);
    const float* glue_above = st.pf[glue].row(y - 1);
    const float* g = st.pf[glue].row(y);
    const float* glue_below = st.pf[glue].row(y + 1);
    const float* G = st.grain.row(y);
    const float* A = st.alum.row(y);
    const float* P = st.pinning.row(y);
    const float* h = st.h.row(y);
    float* kappa = st.kappa.row(y);
    std::uint8_t* pinned = st.pinned.row(y);
    auto open_kappa = [&](int x, float g_here, float h_here) __attribute__((always_inline)) {
        if constexpr (Directed)
            return w[0][x] + w[1][x] * G[x] + w[2][x] * A[x] + w[3][x] * std::min(g_here, 1.f) +
                   w[4][x] * h_here;
        else
            return k0 + k1 * G[x] + k2 * A[x] + k3 * std::min(g_here, 1.f) + k4 * h_here;
    };
    // Only a dry site can pin: where the whole row segment is wet (the body of a
    // stroke) eq. 10's kappa is all there is to compute.
    int dry = 0;
    for (int x = x0; x < x1; ++x)
        dry |= !(rho[x] > 0.f);
    if (!dry) {
#pragma GCC ivdep
        for (int x = x0; x < x1; ++x) {
            pinned[x] = 0;
            kappa[x] = open_kappa(x, g[x], h[x]);
        }
        return;
    }
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
        // Neighbour i of eq. 13 is (x + ex[i], y + ey[i]); i = 1 .. 8 in lattice order,
        // each a constant, so that every read is a plain row load.
        auto at = [&](auto i, const float* above, const float* here, const float* below) __attribute__((always_inline)) {
            constexpr int ex = d2q9::ex[i], ey = d2q9::ey[i];
            return (ey < 0 ? above : ey > 0 ? below : here)[x + ex];
        };
        float arriving_glue = 0.f;
        each_neighbour([&](auto i) __attribute__((always_inline)) {
            const bool wet = at(i, rho_above, rho, rho_below) > 0.f;
            arriving_glue = select(wet, std::max(arriving_glue, at(i, glue_above, g, glue_below)), arriving_glue);
        });
        const float ramp = smoothstep_from_zero(theta, arriving_glue);
        const float sigma = (Directed ? w[5][x] : q0) + q1 * h[x] + q2 * lerpf(G[x], P[x], ramp);
        int below = 1;
        each_neighbour([&](auto i) __attribute__((always_inline)) {
            const float limit = i <= 4 ? sigma : sqrt2 * sigma;
            below &= at(i, rho_above, rho, rho_below) < limit;
        });
        const int pin = below & !(rho[x] > 0.f);
        pinned[x] = std::uint8_t(pin);
        const float open = open_kappa(x, g[x], h[x]);
        kappa[x] = select(pin != 0, pinning_kappa, open);
    }
}

}  // namespace

INKPLAY_VECTOR_CLONES
void blocking(State& st, const InkParams& p, Tile tile)
{
    const int width = st.width(), height = st.height();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const bool interior_row = !st.periodic && y >= 1 && y <= height - 2;
        const int x0 = interior_row ? std::max(tile.x0, 1) : tile.x1;
        const int x1 = interior_row ? std::min(tile.x1, width - 1) : tile.x1;
        if (x0 < x1) {
            if (p.blocking_rows)
                blocking_row<true>(st, p, y, x0, x1);
            else
                blocking_row<false>(st, p, y, x0, x1);
            // The canvas edge (or a periodic seam): the plain phase, site by site.
            if (tile.x0 < x0)
                sim::blocking(st, p, Tile{tile.x0, x0, y, y + 1});
            if (x1 < tile.x1)
                sim::blocking(st, p, Tile{x1, tile.x1, y, y + 1});
        } else {
            sim::blocking(st, p, Tile{tile.x0, tile.x1, y, y + 1});
        }
    }
}

}  // namespace inkplay::sim::fast
