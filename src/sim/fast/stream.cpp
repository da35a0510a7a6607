#include "sim/fast/kernels.h"
#include "sim/stream_link.h"

#include <algorithm>
#include <vector>

namespace inkplay::sim::fast {

namespace {

/// One link at any position (a periodic seam, the canvas edge): the general form.
void link_anywhere(State& st, float epsilon_b, int x, int y, int i, float& loss_here, float& loss_there)
{
    loss_here = loss_there = 0.f;
    int sx, sy;
    if (!neighbour(st, x, y, -d2q9::ex[i], -d2q9::ey[i], sx, sy))
        return;  // a wall: full bounce-back, both values stay where they are
    float& a = st.f[i].row(sy)[sx];               // f_i(x - e_i), streaming towards x
    float& b = st.f[d2q9::opposite[i]].row(y)[x];  // f_opp(x), streaming away
    const float link = float(st.pinned.row(y)[x] | st.pinned.row(sy)[sx]);
    const float kappa_here = st.kappa.row(y)[x], kappa_there = st.kappa.row(sy)[sx];
    const float from_there = a, from_here = b;
    b = pull(kappa_here, kappa_there, link, from_here, from_there, epsilon_b, loss_here);
    a = pull(kappa_there, kappa_here, link, from_there, from_here, epsilon_b, loss_there);
}

}  // namespace

INKPLAY_VECTOR_CLONES
void stream_links(State& st, const InkParams& p, Tile tile, TileBooks& books)
{
    const int width = st.width(), height = st.height();
    const float epsilon_b = p.epsilon_b;
    // Per-thread buffers kept between calls (every entry read was written first): the
    // water lost by the links each site owns, summed over a row's four directions
    // (one ordered sum of doubles per row, not eight: they were a tenth of the
    // step), and the pinned masks of rows y-1 and y as 0/1 floats over the tile and
    // one site either side (a byte-to-float conversion in the link loop would keep
    // it scalar).
    thread_local std::vector<float> loss_buffer, pinned_buffer;
    const int span = tile.x1 - tile.x0 + 2;
    if (loss_buffer.size() < size_t(span))
        loss_buffer.resize(size_t(span));
    if (pinned_buffer.size() < 2 * size_t(span))
        pinned_buffer.resize(2 * size_t(span));
    float* lost = loss_buffer.data() - tile.x0;  // indexed by x
    auto pinned_row = [&](int row) -> float* {  // indexed by x, for x0-1 <= x <= x1
        return pinned_buffer.data() + size_t(row & 1) * span - (tile.x0 - 1);
    };
    auto convert_pinned = [&](int row) {
        const std::uint8_t* in = st.pinned.row(row);
        float* out = pinned_row(row);
        for (int x = std::max(tile.x0 - 1, 0); x <= std::min(tile.x1, width - 1); ++x)
            out[x] = float(in[x]);
    };
    if (tile.y0 >= 1)
        convert_pinned(tile.y0 - 1);
    for (int y = tile.y0; y < tile.y1; ++y) {
        convert_pinned(y);
        const float* kappa = st.kappa.row(y);
        const float* pinned_here = pinned_row(y);
        std::fill(lost + tile.x0, lost + tile.x1, 0.f);
        for (int i : kOwnedDirections) {
            const int dx = d2q9::ex[i], sy = y - d2q9::ey[i];
            // Sites whose link partner x - e_i is inside the canvas take the fast loop;
            // on a closed canvas the rest are walls (nothing moves), on a periodic one
            // they wrap (the general form).
            const bool row_inside = sy >= 0 && sy < height && !st.periodic;
            const int x0 = row_inside ? std::max(tile.x0, dx) : tile.x1;
            const int x1 = row_inside ? std::min(tile.x1, width + dx) : tile.x1;
            if (x0 < x1) {
                float* there = st.f[i].row(sy) - dx;  // f_i(x - e_i), indexed by x
                float* here = st.f[d2q9::opposite[i]].row(y);
                const float* kappa_s = st.kappa.row(sy) - dx;
                const float* pinned_s = pinned_row(sy) - dx;
#pragma GCC ivdep
                for (int x = x0; x < x1; ++x) {
                    const float link = pinned_here[x] + pinned_s[x] > 0.f ? 1.f : 0.f;
                    const float from_there = there[x], from_here = here[x];
                    // The streamed f_i(x) goes where f_opp(x) was, the streamed
                    // f_opp(x - e_i) where f_i(x - e_i) was: the slots of a link are
                    // its own, so tiles never touch the same value.
                    float loss_here, loss_there;
                    here[x] = pull(kappa[x], kappa_s[x], link, from_here, from_there, epsilon_b, loss_here);
                    there[x] = pull(kappa_s[x], kappa[x], link, from_there, from_here, epsilon_b, loss_there);
                    lost[x] += loss_here + loss_there;
                }
            }
            auto link_at = [&](int x) {
                float loss_here, loss_there;
                link_anywhere(st, epsilon_b, x, y, i, loss_here, loss_there);
                lost[x] += loss_here + loss_there;
            };
            const int fast_begin = x0 < x1 ? x0 : tile.x1, fast_end = x0 < x1 ? x1 : tile.x1;
            for (int x = tile.x0; x < fast_begin; ++x)
                link_at(x);
            for (int x = fast_end; x < tile.x1; ++x)
                link_at(x);
        }
        if (epsilon_b > 0.f)  // (else every loss is zero)
            books.boundary += row_sum(lost + tile.x0, tile.x1 - tile.x0);
    }
}

std::array<Plane*, d2q9::q> streamed_lattice(State& st)
{
    std::array<Plane*, d2q9::q> f;
    for (int i = 0; i < d2q9::q; ++i)
        f[i] = &st.f[i];
    for (int i : kOwnedDirections)
        std::swap(f[i], f[d2q9::opposite[i]]);
    return f;
}

void rename_streamed_planes(State& st)
{
    for (int i : kOwnedDirections)
        std::swap(st.f[i], st.f[d2q9::opposite[i]]);
}

void stream_band(State& st, const InkParams& p, const std::array<Plane*, d2q9::q>& lattice, Plane& rho_new,
                 const TileRow& row, TileBooks* books, bool block)
{
    const int y0 = row.tiles[0].y0, y1 = row.tiles[0].y1;
    for (int y = y0; y < y1; ++y) {
        for (size_t k = 0; k < row.tiles.size(); ++k) {
            const Tile segment{row.tiles[k].x0, row.tiles[k].x1, y, y + 1};
            if (y < y1 - 1) {  // (the last row was done before any tile row streamed)
                if (block)
                    fast::blocking(st, p, segment);
                fast::collide(st, p, segment);
            }
            fast::stream_links(st, p, segment, books[row.index[k]]);
        }
        // Row y-1 has had every link into it: its own, row y's (just now), and those
        // of the tiles to its right.
        if (y > y0)
            for (size_t k = 0; k < row.tiles.size(); ++k)
                fast::macroscopic(st, lattice, rho_new, p, Tile{row.tiles[k].x0, row.tiles[k].x1, y - 1, y},
                                  books[row.index[k]]);
    }
}

}  // namespace inkplay::sim::fast
