#include "sim/step/fast/kernels.h"
#include "sim/step/stream_link.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace inkplay::sim::fast {

namespace {

/// One link at any position (a periodic seam, the canvas edge): the general form.
void link_anywhere(State& st, LinkFlux& flux, int x, int y, int i)
{
    int sx, sy;
    float& carried = flux[owned_link(i)].row(y)[x];
    carried = 0.f;
    if (!neighbour(st, x, y, -d2q9::ex[i], -d2q9::ey[i], sx, sy))
        return;  // a wall: full bounce-back, both values stay where they are
    float& a = st.f[i].row(sy)[sx];               // f_i(x - e_i), streaming towards x
    float& b = st.f[d2q9::opposite[i]].row(y)[x];  // f_opp(x), streaming away
    const float kappa_here = st.kappa.row(y)[x], kappa_there = st.kappa.row(sy)[sx];
    const float from_there = a, from_here = b;
    carried = link_flux(kappa_here, kappa_there, from_here, from_there);
    b = pull(kappa_here, kappa_there, from_here, from_there);
    a = pull(kappa_there, kappa_here, from_there, from_here);
}

/// Direction i's links of the sites [x0, x1) of row y, each partner x - e_i inside the
/// canvas (sy = y - ey_i a row of it, x - ex_i a column).
[[gnu::always_inline]] inline void stream_run(State& st, LinkFlux& flux, int y, int i, int x0, int x1)
{
    float* carried = flux[owned_link(i)].row(y);
    const int dx = d2q9::ex[i], sy = y - d2q9::ey[i];
    float* there = st.f[i].row(sy) - dx; // f_i(x - e_i), indexed by x
    float* here = st.f[d2q9::opposite[i]].row(y);
    const float* kappa = st.kappa.row(y);
    const float* kappa_s = st.kappa.row(sy) - dx;
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
        const float from_there = there[x], from_here = here[x];
        // The streamed f_i(x) goes where f_opp(x) was, the streamed f_opp(x - e_i)
        // where f_i(x - e_i) was: the slots of a link are its own, so tiles never touch
        // the same value.
        carried[x] = link_flux(kappa[x], kappa_s[x], from_here, from_there);
        here[x] = pull(kappa[x], kappa_s[x], from_here, from_there);
        there[x] = pull(kappa_s[x], kappa[x], from_there, from_here);
    }
}

/// The four owned links of the sites [x0, x1) of row y in one loop, every partner
/// inside the canvas (y >= 1, 1 <= x0, x1 <= width - 1): each link reads and writes
/// only its own two slots, so the links' order changes no bit (stream_run's values).
template <int... K>
[[gnu::always_inline]] inline void stream_all_links(State& st, LinkFlux& flux, int y, int x0, int x1, std::integer_sequence<int, K...>)
{
    float* const carried[] = {flux[owned_link(kOwnedDirections[K])].row(y)...};
    constexpr int dir[] = {kOwnedDirections[K]...};
    float* const there[] = {(st.f[dir[K]].row(y - d2q9::ey[dir[K]]) - d2q9::ex[dir[K]])...};
    float* const here[] = {st.f[d2q9::opposite[dir[K]]].row(y)...};
    const float* const kappa_s[] = {(st.kappa.row(y - d2q9::ey[dir[K]]) - d2q9::ex[dir[K]])...};
    const float* kappa = st.kappa.row(y);
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
        const float k = kappa[x];
        const float from_there[] = {there[K][x]...}, from_here[] = {here[K][x]...}, ks[] = {kappa_s[K][x]...};
        ((carried[K][x] = link_flux(k, ks[K], from_here[K], from_there[K])), ...);
        ((here[K][x] = pull(k, ks[K], from_here[K], from_there[K])), ...);
        ((there[K][x] = pull(ks[K], k, from_there[K], from_here[K])), ...);
    }
}

}  // namespace

INKPLAY_VECTOR_CLONES
void stream_links(State& st, LinkFlux& flux, Tile tile)
{
    const int width = st.width(), height = st.height();
    for (int y = tile.y0; y < tile.y1; ++y) {
        // Where every owned link's partner is inside the canvas, all four in one loop.
        const bool all_inside = !st.periodic && y >= 1 && y < height;
        const int both0 = all_inside ? std::max(tile.x0, 1) : tile.x1;
        const int both1 = all_inside ? std::max(both0, std::min(tile.x1, width - 1)) : tile.x1;
        if (both0 < both1)
            stream_all_links(st, flux, y, both0, both1, std::make_integer_sequence<int, 4>());
        for (int i : kOwnedDirections) {
            const int dx = d2q9::ex[i], sy = y - d2q9::ey[i];
            // Sites whose link partner x - e_i is inside the canvas take the fast loop;
            // on a closed canvas the rest are walls (nothing moves), on a periodic one
            // they wrap (the general form).
            const bool row_inside = sy >= 0 && sy < height && !st.periodic;
            const int x0 = row_inside ? std::max(tile.x0, dx) : tile.x1;
            const int x1 = row_inside ? std::min(tile.x1, width + dx) : tile.x1;
            if (x0 < x1) { // (less the sites done above)
                stream_run(st, flux, y, i, x0, std::min(x1, both0 < both1 ? both0 : x1));
                stream_run(st, flux, y, i, std::max(x0, both0 < both1 ? both1 : x1), x1);
            }
            const int fast_begin = x0 < x1 ? x0 : tile.x1, fast_end = x0 < x1 ? x1 : tile.x1;
            for (int x = tile.x0; x < fast_begin; ++x)
                link_anywhere(st, flux, x, y, i);
            for (int x = fast_end; x < tile.x1; ++x)
                link_anywhere(st, flux, x, y, i);
        }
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

void stream_band(State& st, LinkFlux& flux, const InkParams& p, const std::array<Plane*, d2q9::q>& lattice,
                 Plane& rho_new, const Plane& dry_share, const TileRow& row, TileBooks* books, bool block)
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
            fast::stream_links(st, flux, segment);
        }
        // Row y-1 has had every link into it: its own, row y's (just now), and those
        // of the tiles to its right.
        if (y > y0)
            for (size_t k = 0; k < row.tiles.size(); ++k)
                fast::macroscopic(st, lattice, rho_new, p, dry_share, Tile{row.tiles[k].x0, row.tiles[k].x1, y - 1, y},
                                  books[row.index[k]]);
    }
}

}  // namespace inkplay::sim::fast
