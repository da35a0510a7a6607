#include "sim/step/fast/kernels.h"

#include <algorithm>

namespace inkplay::sim::fast {

INKPLAY_VECTOR_CLONES
void deposit(State& st, const InkParams&, const Stamp& stamp, Tile tile, TileBooks& books)
{
    const int nc = st.channels.count();
    constexpr int kBlock = 256;  // sites per pass: the amounts stay in L1 between the passes
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* water = stamp.water.row(y);
        float* s = st.s.row(y);
        std::uint8_t* deposited = st.deposited.row(y);
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            int wet = 0;
            for (int j = 0; j < n; ++j)
                wet |= water[b0 + j] > 0.f;
            if (!wet)  // (most of a frame outside the stroke: only its water is read)
                continue;
            for (int c = 0; c < nc; ++c) {  // ps holds concentrations: mixed by the amounts of water
                float* ps = st.ps[c].row(y) + b0;
                const float* conc = stamp.conc[c].row(y) + b0;
#pragma GCC ivdep
                for (int j = 0; j < n; ++j) {
                    const float before = s[b0 + j], after = before + water[b0 + j];
                    ps[j] = select(water[b0 + j] > 0.f, (ps[j] * before + conc[j] * water[b0 + j]) / after, ps[j]);
                }
            }
#pragma GCC ivdep
            for (int j = 0; j < n; ++j) {
                const int x = b0 + j;
                const bool wets = water[x] > 0.f;
                s[x] = select(wets, s[x] + water[x], s[x]);
                deposited[x] = wets ? std::uint8_t(1) : deposited[x];
            }
            books.water = true;
        }
    }
}

}  // namespace inkplay::sim::fast
