#include "sim/step/phases.h"

#include <algorithm>

namespace inkplay::sim {

void deposit(State& st, const InkParams&, const Stamp& stamp, Tile tile, TileBooks& books)
{
    const int nc = st.channels.count();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* water = stamp.water.row(y);
        float* s = st.s.row(y);
        std::uint8_t* deposited = st.deposited.row(y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            if (!(water[x] > 0.f))
                continue;
            // The stamp's water and pigment go to the surface whole; how readily the
            // paper takes them up (thesis 4.3.1's receptivity) is the seep's (seep.cpp).
            const float before = s[x], after = before + water[x];
            for (int c = 0; c < nc; ++c) {  // ps holds concentrations: mixed by the amounts of water
                float& ps = st.ps[c].row(y)[x];
                ps = (ps * before + stamp.conc[c].row(y)[x] * water[x]) / after;
            }
            s[x] = after;
            deposited[x] = 1;
            books.water = true;
        }
    }
}

}  // namespace inkplay::sim
