#include "sim/phases.h"

#include <algorithm>

namespace inkplay::sim {

void deposit(State& st, const InkParams& p, const Stamp& stamp, Tile tile, TileBooks& books)
{
    const int nc = st.channels.count();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* water = stamp.water.row(y);
        const float* rho = st.rho.row(y);
        float* s = st.s.row(y);
        std::uint8_t* deposited = st.deposited.row(y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            if (!(water[x] > 0.f))
                continue;
            // Thesis 4.3.1: paper receptivity; wet paper takes up only base_mask.
            const float mask = std::max(1.f - rho[x] / p.lambda, p.base_mask);
            const float added = water[x] * mask;
            const float before = s[x], after = before + added;
            // ps holds concentrations: mix them by the amounts of water.
            for (int c = 0; c < nc; ++c) {
                float& ps = st.ps[c].row(y)[x];
                ps = (ps * before + stamp.conc[c].row(y)[x] * added) / after;
            }
            s[x] = after;
            deposited[x] = 1;
            books.water = true;
        }
    }
}

}  // namespace inkplay::sim
