#include "sim/math.h"
#include "sim/phases.h"
#include "sim/stream_link.h"
#include "sim/vector_clones.h"

#include <vector>

namespace inkplay::sim {


INKPLAY_VECTOR_CLONES
void stream(const State& st, const InkParams& p, Scratch& scratch, Tile tile, TileBooks& books)
{
    const int width = st.width(), height = st.height();
    const float epsilon_b = p.epsilon_b;  // a local: the compiler cannot prove p is not written
    // Per-thread buffers, kept between calls: no allocation or zeroing per tile (every
    // entry a tile reads, it has written first).
    thread_local std::vector<float> loss_buffer, pinned_buffer;
    if (loss_buffer.size() < size_t(width))
        loss_buffer.resize(width);
    float* loss = loss_buffer.data();
    // The pinned masks of rows y-1, y, y+1 as 0/1 floats over the tile and one site
    // either side: a byte-to-float conversion in the pull loop would keep it scalar.
    const int span = tile.x1 - tile.x0 + 2;
    if (pinned_buffer.size() < 3 * size_t(span))
        pinned_buffer.resize(3 * size_t(span));
    auto pinned_row = [&](int row) -> const float* {  // indexed by x, for x0-1 <= x <= x1
        return pinned_buffer.data() + size_t(row - (tile.y0 - 1)) % 3 * span - (tile.x0 - 1);
    };
    auto convert_pinned = [&](int row) {
        if (row < 0 || row >= height)
            return;
        float* out = pinned_buffer.data() + size_t(row - (tile.y0 - 1)) % 3 * span;
        const std::uint8_t* in = st.pinned.row(row);
        for (int x = std::max(tile.x0 - 1, 0); x <= std::min(tile.x1, width - 1); ++x)
            out[x - (tile.x0 - 1)] = float(in[x]);
    };
    convert_pinned(tile.y0 - 1);
    convert_pinned(tile.y0);
    for (int y = tile.y0; y < tile.y1; ++y) {
        convert_pinned(y + 1);
        const float* kappa = st.kappa.row(y);
        const std::uint8_t* pinned = st.pinned.row(y);
        const float* pinned_here = pinned_row(y);
        std::copy(st.f[0].row(y) + tile.x0, st.f[0].row(y) + tile.x1, scratch.f[0].row(y) + tile.x0);  // rest
        for (int i = 1; i < d2q9::q; ++i) {
            const int k = d2q9::opposite[i];
            const float* fk = st.f[k].row(y);
            float* out = scratch.f[i].row(y);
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
                const float* pinned_s = pinned_row(sy) - dx;
                const float* fi_s = st.f[i].row(sy) - dx;
#pragma GCC ivdep
                for (int x = x0; x < x1; ++x) {
                    // float(pinned[x] | pinned_s[x]), from the 0/1 floats
                    const float link = pinned_here[x] + pinned_s[x] > 0.f ? 1.f : 0.f;
                    out[x] = pull(kappa[x], kappa_s[x], link, fk[x], fi_s[x], epsilon_b, loss[x]);
                }
            }
            // The sites the fast loop left: the tile's ends (or all of it).
            auto edge = [&](int x) {
                int sx, sy2;
                if (neighbour(st, x, y, -d2q9::ex[i], -d2q9::ey[i], sx, sy2)) {
                    const float pinned_link = float(pinned[x] | st.pinned.row(sy2)[sx]);
                    out[x] = pull(kappa[x], st.kappa.row(sy2)[sx], pinned_link, fk[x], st.f[i].row(sy2)[sx],
                                  epsilon_b, loss[x]);
                } else {
                    out[x] = fk[x];  // a wall: everything bounces, nothing evaporates
                    loss[x] = 0.f;
                }
            };
            const int fast_begin = x0 < x1 ? x0 : tile.x1, fast_end = x0 < x1 ? x1 : tile.x1;
            for (int x = tile.x0; x < fast_begin; ++x)
                edge(x);
            for (int x = fast_end; x < tile.x1; ++x)
                edge(x);
            if (epsilon_b > 0.f)  // (else every loss is zero)
                books.boundary += row_sum(loss + tile.x0, tile.x1 - tile.x0);
        }
    }
}

}  // namespace inkplay::sim
