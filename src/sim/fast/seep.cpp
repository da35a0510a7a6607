#include "sim/fast/kernels.h"
#include "sim/math.h"

#include <algorithm>

namespace inkplay::sim::fast {

INKPLAY_VECTOR_CLONES
void seep(State& st, const InkParams& p, Tile tile, TileBooks& books)
{
    const int nc = st.channels.count();
    const float pi = p.pi;
    constexpr int kBlock = 256;  // sites per pass: phi stays in L1 between the passes
    float phi[kBlock];
    for (int y = tile.y0; y < tile.y1; ++y) {
        float* s = st.s.row(y);
        float* rho = st.rho.row(y);
        std::uint8_t* deposited = st.deposited.row(y);
        bool water = false;
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            int seeping = 0;
            for (int j = 0; j < n; ++j) {  // eq. 7: the fibres take what they have room for
                phi[j] = clampf(s[b0 + j], 0.f, pi - rho[b0 + j]);
                seeping |= phi[j] > 0.f;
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
            for (int i = 0; i < d2q9::q && seeping; ++i) {  // at rest: momentum unchanged
                float* f = st.f[i].row(y) + b0;
                const float w = d2q9::w[i];
#pragma GCC ivdep
                for (int j = 0; j < n; ++j)
                    f[j] = select(phi[j] > 0.f, f[j] + w * phi[j], f[j]);
            }
            int wet_surface = 0;
#pragma GCC ivdep
            for (int j = 0; j < n && seeping; ++j) {
                const int x = b0 + j;
                const bool seeps = phi[j] > 0.f;
                s[x] = select(seeps, s[x] - phi[j], s[x]);
                rho[x] = select(seeps, rho[x] + phi[j], rho[x]);
            }
#pragma GCC ivdep
            for (int j = 0; j < n; ++j) {
                const int x = b0 + j;
                deposited[x] = 0;  // no velocity to impose this step (the plain seep does that)
                wet_surface |= s[x] != 0.f;
            }
            water |= wet_surface != 0;
        }
        books.water |= water;
    }
}

}  // namespace inkplay::sim::fast
