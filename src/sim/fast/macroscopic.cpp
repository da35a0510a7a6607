#include "sim/fast/kernels.h"
#include "sim/fast/lattice_terms.h"
#include "sim/math.h"
#include "sim/stream_link.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace inkplay::sim::fast {

namespace {

constexpr int kBlock = 256;

/// What one block of sites leaves for the scalar pass after it (in site order).
struct BlockNotes {
    float before[kBlock], after[kBlock];  ///< rho before and after evaporation
    float speed[kBlock];                  ///< the raw lattice speed, for the guard
    int bad[kBlock];                      ///< the guard failed here
    int evaporates[kBlock];
};

template <int... I>
[[gnu::always_inline]] inline void macroscopic_block(float* const* rows, float* rho_out, float* ux_out, float* uy_out, int x0, int n,
                       const InkParams& p, BlockNotes& notes, int& water, std::integer_sequence<int, I...>)
{
    float* const f[d2q9::q] = {(rows[I] + x0)...};
    const float rho0 = p.rho0, epsilon_s = p.epsilon_s, speed_scale = p.speed_scale;
    const bool evaporation = epsilon_s > 0.f;
    const float limit = kMaxLatticeSpeed;
    int any = 0;
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const float fi[d2q9::q] = {f[I][j]...};
        float rho = (0.f + ... + fi[I]);  // eq. 3 and 4, in sim::macroscopic's order
        float mx, my;
        momentum(fi, mx, my, std::integer_sequence<int, I...>());  // (without the zero terms: lattice_terms.h)
        float ux = mx / rho0, uy = my / rho0;
        const float speed = std::sqrt(ux * ux + uy * uy);
        notes.speed[j] = speed;
        notes.bad[j] = !(rho >= kNegativeDensityTolerance && speed <= kDivergedLatticeSpeed);
        // Surface evaporation, never below zero; every f_i shrinks alike.
        const bool evaporates = evaporation && rho > 0.f;
        const float after = std::max(rho - epsilon_s, 0.f);
        const float keep = after / rho;
        const float out[d2q9::q] = {select(evaporates, fi[I] * keep, fi[I])...};
        ((f[I][j] = out[I]), ...);
        notes.before[j] = rho;
        notes.after[j] = after;
        notes.evaporates[j] = evaporates;
        rho = select(evaporates, after, rho);
        const bool stopped = evaporates && after == 0.f;
        ux = select(stopped, 0.f, ux);
        uy = select(stopped, 0.f, uy);
        clamp_speed_branch_free(ux, uy, limit);
        rho_out[x0 + j] = rho;
        ux_out[x0 + j] = speed_scale * ux;
        uy_out[x0 + j] = speed_scale * uy;
        any |= (0 | ... | int(out[I] != 0.f));  // even a stray f keeps the tile awake
    }
    water |= any;
}

}  // namespace

INKPLAY_VECTOR_CLONES
void macroscopic(State& st, const std::array<Plane*, d2q9::q>& lattice, Plane& rho_new, const InkParams& p, Tile tile,
                 TileBooks& books)
{
    BlockNotes notes;
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* f[d2q9::q];
        for (int i = 0; i < d2q9::q; ++i)
            f[i] = lattice[i]->row(y);
        double evaporated = 0.0;
        int water = 0;
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            macroscopic_block(f, rho_new.row(y), st.ux.row(y), st.uy.row(y), b0, n, p, notes, water,
                              std::make_integer_sequence<int, d2q9::q>());
            int any_bad = 0;
            for (int j = 0; j < n; ++j)
                any_bad |= notes.bad[j];
            for (int j = 0; j < n && any_bad; ++j) {  // in site order: the guard's first site
                const Divergence& d = books.divergence;
                if (notes.bad[j] && (!d.found || y < d.y || (y == d.y && b0 + j < d.x)))
                    books.divergence = {true, b0 + j, y, notes.before[j], notes.speed[j]};
            }
            evaporated += ordered_sum(n, [&](int j) {
                const double gone = double(notes.before[j]) - double(notes.after[j]);
                return notes.evaporates[j] ? gone : 0.0;
            });
        }
        books.surface += evaporated;
        books.water |= water != 0;
    }
}

}  // namespace inkplay::sim::fast
