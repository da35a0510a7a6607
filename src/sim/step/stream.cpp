#include "sim/math.h"
#include "sim/step/phases.h"
#include "sim/step/stream_link.h"
#include "image/vector_clones.h"

namespace inkplay::sim {

INKPLAY_VECTOR_CLONES
void stream(const State& st, const InkParams&, Scratch& scratch, Tile tile)
{
    const int width = st.width(), height = st.height();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* kappa = st.kappa.row(y);
        std::copy(st.f[0].row(y) + tile.x0, st.f[0].row(y) + tile.x1, scratch.f[0].row(y) + tile.x0);  // rest
        for (int i = 1; i < d2q9::q; ++i) {
            const int k = d2q9::opposite[i];
            const float* fk = st.f[k].row(y);
            float* out = scratch.f[i].row(y);
            // The owned links (link_flux.h) record the water they carried: x owns its
            // link to x - e_i for the four directions of kLinkDirections.
            const int owned = owned_link(i);
            float* flux = owned >= 0 ? scratch.transport.flux[owned].row(y) : nullptr;
            // Sites whose source x - e_i is inside the canvas take the fast loop; the
            // rest (the canvas edge, a closed wall with full bounce-back, or a
            // periodic seam) the general one.
            const int sy = y - d2q9::ey[i];
            const bool row_inside = sy >= 0 && sy < height && !st.periodic;
            const int x0 = row_inside ? std::max(tile.x0, d2q9::ex[i]) : tile.x1;
            const int x1 = row_inside ? std::min(tile.x1, width + d2q9::ex[i]) : tile.x1;
            if (x0 < x1) {
                const int dx = d2q9::ex[i];
                const float* kappa_s = st.kappa.row(sy) - dx;
                const float* fi_s = st.f[i].row(sy) - dx;
#pragma GCC ivdep
                for (int x = x0; x < x1; ++x)
                    out[x] = pull(kappa[x], kappa_s[x], fk[x], fi_s[x]);
                if (flux)
#pragma GCC ivdep
                    for (int x = x0; x < x1; ++x)
                        flux[x] = link_flux(kappa[x], kappa_s[x], fk[x], fi_s[x]);
            }
            // The sites the fast loop left: the tile's ends (or all of it).
            auto edge = [&](int x) {
                int sx, sy2;
                const bool inside = neighbour(st, x, y, -d2q9::ex[i], -d2q9::ey[i], sx, sy2);
                if (inside)
                    out[x] = pull(kappa[x], st.kappa.row(sy2)[sx], fk[x], st.f[i].row(sy2)[sx]);
                else
                    out[x] = fk[x];  // a wall: everything bounces
                if (flux)
                    flux[x] = inside ? link_flux(kappa[x], st.kappa.row(sy2)[sx], fk[x], st.f[i].row(sy2)[sx]) : 0.f;
            };
            const int fast_begin = x0 < x1 ? x0 : tile.x1, fast_end = x0 < x1 ? x1 : tile.x1;
            for (int x = tile.x0; x < fast_begin; ++x)
                edge(x);
            for (int x = fast_end; x < tile.x1; ++x)
                edge(x);
        }
    }
}

}  // namespace inkplay::sim
