#include "sim/step/fast/kernels.h"
#include "sim/step/fast/lattice_terms.h"
#include "sim/math.h"
#include "sim/step/stream_link.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace inkplay::sim::fast {

namespace {

constexpr int kBlock = 256;

/// What one block of sites leaves for the scalar pass after it (in site order).
struct BlockNotes {
    float rate[kBlock];                   ///< evaporation_rate() of each site
    float sides[kBlock];                  ///< its epsilon_b share, for the books
    float before[kBlock], after[kBlock];  ///< rho before and after evaporation
    float speed[kBlock];                  ///< the raw lattice speed, for the guard
    int bad[kBlock];                      ///< the guard failed here
    int evaporates[kBlock];
};

/// evaporation_rate() of the n sites from x0 of row y, epsilon_b on `dry_share`,
/// the share of dry paper around each (edge_band.h).
[[gnu::always_inline]] inline void evaporation_rates(const State& st, const Plane& dry_share, const InkParams& p, int y,
                                                     int x0, int n, BlockNotes& notes)
{
    const float* relief = st.relief.row(y) + x0;
    const float epsilon_b = p.epsilon_b;
    const float* exposed_row = dry_share.row(y) + x0;
    for (int j = 0; j < n; ++j)
        notes.sides[j] = exposed_row[j];
    const float* eps_s = site_row(p.epsilon_s_at, y);
    const float* eps_b = site_row(p.epsilon_b_at, y);
    if (eps_s || eps_b) {  // directed (art direction): the same sums with the sites' values
        for (int j = 0; j < n; ++j) {
            const float exposed = notes.sides[j], b = at_site(eps_b, epsilon_b, x0 + j);
            notes.rate[j] = evaporation_rate(at_site(eps_s, p.epsilon_s, x0 + j), b, p.epsilon_relief, exposed,
                                             relief[j]);
            notes.sides[j] = b * exposed;
        }
        return;
    }
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const float exposed = notes.sides[j];
        notes.rate[j] = evaporation_rate(p, exposed, relief[j]);
        notes.sides[j] = epsilon_b * exposed;
    }
}

/// Directed: speedScale per site from `scale` (the row; art direction).
template <bool Directed, int... I>
[[gnu::always_inline]] inline void macroscopic_block(float* const* rows, float* rho_out, float* ux_out, float* uy_out,
                                                     float* evaporated, int x0, int n, const InkParams& p,
                                                     BlockNotes& notes, int& water, const float* scale,
                                                     std::integer_sequence<int, I...>)
{
    float* const f[d2q9::q] = {(rows[I] + x0)...};
    const float rho0 = p.rho0, speed_scale = p.speed_scale;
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
        // Evaporation, never below zero; every f_i shrinks alike.
        const float rate = notes.rate[j];
        const bool evaporates = rho > 0.f && rate > 0.f;
        const float after = std::max(rho - rate, 0.f);
        const float keep = after / rho;
        const float out[d2q9::q] = {select(evaporates, fi[I] * keep, fi[I])...};
        ((f[I][j] = out[I]), ...);
        notes.before[j] = rho;
        notes.after[j] = after;
        notes.evaporates[j] = evaporates;
        evaporated[x0 + j] = select(evaporates, rho - after, 0.f);
        rho = select(evaporates, after, rho);
        const bool stopped = evaporates && after == 0.f;
        ux = select(stopped, 0.f, ux);
        uy = select(stopped, 0.f, uy);
        clamp_speed_branch_free(ux, uy, limit);
        rho_out[x0 + j] = rho;
        const float s = Directed ? scale[x0 + j] : speed_scale;
        ux_out[x0 + j] = s * ux;
        uy_out[x0 + j] = s * uy;
        any |= (0 | ... | int(out[I] != 0.f));  // even a stray f keeps the tile awake
    }
    water |= any;
}

}  // namespace

INKPLAY_VECTOR_CLONES
void macroscopic(State& st, const std::array<Plane*, d2q9::q>& lattice, Plane& rho_new, const InkParams& p,
                 const Plane& dry_share, Tile tile, TileBooks& books)
{
    BlockNotes notes;
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* f[d2q9::q];
        for (int i = 0; i < d2q9::q; ++i)
            f[i] = lattice[i]->row(y);
        double surface = 0.0, boundary = 0.0;
        int water = 0;
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            evaporation_rates(st, dry_share, p, y, b0, n, notes);
            if (const float* scale = site_row(p.speed_scale_at, y))
                macroscopic_block<true>(f, rho_new.row(y), st.ux.row(y), st.uy.row(y), st.evaporated.row(y), b0, n, p,
                                        notes, water, scale, std::make_integer_sequence<int, d2q9::q>());
            else
                macroscopic_block<false>(f, rho_new.row(y), st.ux.row(y), st.uy.row(y), st.evaporated.row(y), b0, n,
                                         p, notes, water, nullptr, std::make_integer_sequence<int, d2q9::q>());
            int any_bad = 0;
            for (int j = 0; j < n; ++j)
                any_bad |= notes.bad[j];
            for (int j = 0; j < n && any_bad; ++j) {  // in site order: the guard's first site
                const Divergence& d = books.divergence;
                if (notes.bad[j] && (!d.found || y < d.y || (y == d.y && b0 + j < d.x)))
                    books.divergence = {true, b0 + j, y, notes.before[j], notes.speed[j]};
            }
            if (!books.count_evaporation)
                continue;
            // The books, as sim::macroscopic splits them (summed in ordered_sum's order).
            boundary += ordered_sum(n, [&](int j) {
                const double gone = double(notes.before[j]) - double(notes.after[j]);
                return notes.evaporates[j] ? std::min(gone, double(notes.sides[j])) : 0.0;
            });
            surface += ordered_sum(n, [&](int j) {
                const double gone = double(notes.before[j]) - double(notes.after[j]);
                return notes.evaporates[j] ? gone - std::min(gone, double(notes.sides[j])) : 0.0;
            });
        }
        books.surface += surface;
        books.boundary += boundary;
        books.water |= water != 0;
    }
}

}  // namespace inkplay::sim::fast
