#include "sim/math.h"
#include "sim/step/phases.h"

#include <algorithm>
#include <cmath>

namespace inkplay::sim {

void macroscopic(State& st, const InkParams& p, const Plane& dry_share, Tile tile, TileBooks& books)
{
    for (int y = tile.y0; y < tile.y1; ++y) {
        double surface = 0.0, boundary = 0.0;
        bool water = false;
        for (int x = tile.x0; x < tile.x1; ++x) {
            float rho = 0.f, mx = 0.f, my = 0.f;
            for (int i = 0; i < d2q9::q; ++i) {  // eq. 3 and 4
                const float fi = st.f[i].row(y)[x];
                rho += fi;
                mx += float(d2q9::ex[i]) * fi;
                my += float(d2q9::ey[i]) * fi;
            }
            float ux = mx / p.rho0, uy = my / p.rho0;
            const float speed = std::sqrt(ux * ux + uy * uy);
            // Guard: NaN and infinity fail every comparison, so test for "not good".
            if (!books.divergence.found && !(rho >= kNegativeDensityTolerance && speed <= kDivergedLatticeSpeed))
                books.divergence = {true, x, y, rho, speed};
            float evaporated = 0.f;
            const float exposed = dry_share.row(y)[x];
            const float epsilon_b = at_site(site_row(p.epsilon_b_at, y), p.epsilon_b, x);
            const float rate = evaporation_rate(at_site(site_row(p.epsilon_s_at, y), p.epsilon_s, x), epsilon_b,
                                                p.epsilon_relief, exposed, st.relief.row(y)[x]);
            if (rho > 0.f && rate > 0.f) {
                // Evaporation, never below zero; every f_i shrinks alike, so the
                // velocity is unchanged.
                const float after = std::max(rho - rate, 0.f);
                const float keep = after / rho;
                for (int i = 0; i < d2q9::q; ++i)
                    st.f[i].row(y)[x] *= keep;
                evaporated = rho - after;
                // The books: the boundary's share is what epsilon_b added to the rate.
                const double from_sides = std::min(double(evaporated), double(epsilon_b * exposed));
                const double from_top = double(evaporated) - from_sides;
                if (books.count_evaporation) {
                    surface += from_top;
                    boundary += double(evaporated) - from_top;
                }
                rho = after;
                if (after == 0.f)
                    ux = uy = 0.f;
            }
            st.evaporated.row(y)[x] = evaporated;
            // Thesis 5.1: the lattice velocity is clamped, the stored one is scaled.
            clamp_speed(ux, uy, kMaxLatticeSpeed);
            st.rho.row(y)[x] = rho;
            for (int i = 0; i < d2q9::q; ++i)  // even a stray f keeps the tile awake
                water |= st.f[i].row(y)[x] != 0.f;
            const float scale = at_site(site_row(p.speed_scale_at, y), p.speed_scale, x);  // (art direction)
            st.ux.row(y)[x] = scale * ux;
            st.uy.row(y)[x] = scale * uy;
        }
        books.surface += surface;
        books.boundary += boundary;
        books.water |= water;
    }
}

}  // namespace inkplay::sim
