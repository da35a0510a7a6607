#include "sim/fast/kernels.h"

#include "common/error.h"
#include "sim/math.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace inkplay::sim::fast {

namespace {

constexpr int kBlock = 128;
constexpr int kEdge = 16;  ///< sites at either side of the canvas advected in short blocks

/// sim::advect's back trace (eq. 15) for a block of sites, branch-free so that it
/// vectorises: every corner computed, a dry corner contributing an exact +0 where the
/// plain trace skips it, which leaves every sum (non-negative weights, never -0) with
/// the same bits.
///
/// Two ways to find the corners. With the default flow parameters a trace moves less
/// than one site per axis (pfBackDistribution x speedScale x 0.15 < 1), so the four
/// corners lie in the 3x3 neighbourhood of the site: the block is "local" and every
/// corner value is one of three contiguous row loads picked by a select (`left`,
/// `up`). Otherwise (faster flow, or the canvas edge) the corners are gathered
/// through clamped offsets. Both pick the same values, so the bits do not depend on
/// which way a block took.
struct Traces {
    bool local;                      ///< corners from the 3x3 window, else gathered
    std::int32_t offset[4][kBlock];  ///< gathered: corner offsets into any plane, clamped inside
    std::int32_t left[kBlock];       ///< local: 1 if the corners' left column is x - 1 (else x)
    std::int32_t up[kBlock];         ///< local: 1 if the corners' top row is y - 1 (else y)
    float weight[4][kBlock];         ///< bilinear weight, 0 for a dry corner
    float tx[kBlock], ty[kBlock], bx[kBlock], by[kBlock];
    std::int32_t cx0[kBlock], cy0[kBlock];
    float total[kBlock];
    float hinder[kBlock];
    float kept[kBlock], gained[kBlock];  ///< the shares of the water the site kept and gained (sim::advect)
    int usable[kBlock];
    int mode[kBlock];  ///< 0 dry: keep; 1 newly wet: eq. 14; 2 traced
    bool newly_wet;    ///< some site of the block is in mode 1
};

enum : int { kKeep = 0, kNewlyWet = 1, kTraced = 2 };

/// The value at corner k of site j from the three rows around it (above, at, below
/// the site, each indexed at the site's column), as the window path picks it.
struct Window {
    const float* rows[3];
    [[gnu::always_inline]] float corner(int k, int j, std::int32_t left, std::int32_t up) const
    {
        // The corner's row: top (k < 2) is y-1 if `up` else y; bottom is y if `up` else y+1.
        const float* above = rows[0] + j;
        const float* at = rows[1] + j;
        const float* below = rows[2] + j;
        auto column = [&](const float* row) __attribute__((always_inline)) {  // left corner (k even) or right corner
            return (k & 1) ? select(left != 0, row[0], row[1]) : select(left != 0, row[-1], row[0]);
        };
        return (k >> 1) ? select(up != 0, column(at), column(below)) : select(up != 0, column(above), column(at));
    }
};

/// One site's back trace (eq. 15): where it lands, its bilinear fractions, its
/// hindrance and what advection does there.
struct SiteTrace {
    float bx, by, tx, ty, hinder;
    float kept, gained;  ///< = sim::advect's shares of the water kept and gained
    int cx0, cy0;
    int left, up;  ///< the local window's corner columns and rows (Traces::left, up)
    int far;       ///< the corners are not all in the 3x3 window
    int mode;
};

[[gnu::always_inline]] inline SiteTrace trace_site(int x, int y, float ux, float uy, float rho, float rho_prev,
                                                   float evaporated, float back, float gamma, float varsigma)
{
    SiteTrace s;
    s.bx = float(x) - back * ux;
    s.by = float(y) - back * uy;
    const float speed = std::sqrt(ux * ux + uy * uy);
    s.hinder = lerpf(1.f, gamma, smoothstep_from_zero(varsigma, speed));
    const float water = rho + evaporated;  // (> 0 where they are used: mode kTraced)
    s.kept = std::min(water, rho_prev) / water;
    s.gained = std::max(water - rho_prev, 0.f) / water;
    s.cx0 = (int)std::floor(s.bx);
    s.cy0 = (int)std::floor(s.by);
    s.tx = s.bx - float(s.cx0);
    s.ty = s.by - float(s.cy0);
    const int dx = s.cx0 - x, dy = s.cy0 - y;
    s.far = (dx < -1) | (dx > 0) | (dy < -1) | (dy > 0);
    s.left = dx == -1;
    s.up = dy == -1;
    s.mode = !(rho > 0.f) ? kKeep : !(rho_prev > 0.f) ? kNewlyWet : kTraced;
    return s;
}

/// A local trace's weights (bilinear times the corner's water, 0 for a dry corner:
/// = sim::advect's), their total and whether the trace is usable; `water(k)`: the
/// water of corner k.
struct SiteWeights {
    float weight[4];
    float total;
    int usable;
};

template <typename Water>
[[gnu::always_inline]] inline SiteWeights local_weights(float bx, float by, float tx, float ty, int cx0, int cy0,
                                                        Water&& water)
{
    // |b - g| < 0.5 on both axes, for the corner g on either side: the plain trace's
    // comparisons, term for term
    const float gx = float(cx0), gy = float(cy0);
    const int near_x[2] = {std::fabs(bx - gx) < 0.5f, std::fabs(bx - (gx + 1.f)) < 0.5f};
    const int near_y[2] = {std::fabs(by - gy) < 0.5f, std::fabs(by - (gy + 1.f)) < 0.5f};
    SiteWeights w;
    float total = 0.f;
    int near_dry = 0;
    auto corner = [&](auto k_) __attribute__((always_inline)) {  // k as a constant: no control flow in the loop
        constexpr int k = decltype(k_)::value;
        const float corner_water = water(k);
        const int is_wet = corner_water > 0.f;
        const float wx = (k & 1) ? tx : 1.f - tx;
        const float wy = (k >> 1) ? ty : 1.f - ty;
        const float weight = select(is_wet != 0, wx * wy * corner_water, 0.f);
        near_dry |= (1 - is_wet) & near_x[k & 1] & near_y[k >> 1];
        w.weight[k] = weight;
        total += weight;
    };
    unrolled<4>(corner);
    w.total = total;
    w.usable = (1 - near_dry) & (total > 0.f);
    return w;
}

/// Eq. 15's result for one site and constituent: the weighted corners (`corner(k)`),
/// then the hindrance lerp.
template <typename Corner>
[[gnu::always_inline]] inline float blend_site(const SiteWeights& w, int mode, float hinder, float kept, float gained,
                                               float own, Corner&& corner)
{
    float sum = 0.f;
    sum += select(w.weight[0] > 0.f, w.weight[0] * corner(0), 0.f);
    sum += select(w.weight[1] > 0.f, w.weight[1] * corner(1), 0.f);
    sum += select(w.weight[2] > 0.f, w.weight[2] * corner(2), 0.f);
    sum += select(w.weight[3] > 0.f, w.weight[3] * corner(3), 0.f);
    const float traced = select(w.usable != 0, sum / w.total, own);
    return select(mode == kTraced, lerpf(traced, own, hinder) * kept + traced * (1.f - hinder) * gained, own);
}

/// `rho_rows`, if given: rho of rows y-1, y, y+1 indexed by x, for x0-1 <= x <= x0+n,
/// 0 outside the canvas (outside counts as dry, as in the plain trace); then the
/// block must be local (else t.local is false and nothing else is filled in).
/// The hindrance's gamma and varsigma at row y from x0 where a shot directs them (art
/// direction: its plane's row or the row of its value), for trace_site.
struct HindranceRows {
    const float *gamma, *varsigma;
    HindranceRows(const State& st, const InkParams& p, int y, int x0)
    {
        gamma = (p.gamma_at ? p.gamma_at->row(y) : p.hindrance_rows) + x0;
        varsigma = (p.varsigma_at ? p.varsigma_at->row(y) : p.hindrance_rows + st.width()) + x0;
    }
};

template <bool Directed>
[[gnu::always_inline]] inline void trace_block(const State& st, const InkParams& p, int y, int x0, int n,
                                               Traces& t, const float* const* rho_rows = nullptr)
{
    const int width = st.width(), height = st.height();
    const float* rho = st.rho.row(y) + x0;
    const float* rho_prev = st.rho_prev.row(y) + x0;
    const float* evaporated = st.evaporated.row(y) + x0;
    const float* ux = st.ux.row(y) + x0;
    const float* uy = st.uy.row(y) + x0;
    const float back = p.pf_back_distribution, gamma = p.gamma, varsigma = p.varsigma;
    const float* gamma_row = nullptr;
    const float* varsigma_row = nullptr;
    if constexpr (Directed) {
        const HindranceRows rows(st, p, y, x0);
        gamma_row = rows.gamma, varsigma_row = rows.varsigma;
    }
    int far = 0, newly_wet = 0;
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const SiteTrace s = trace_site(x0 + j, y, ux[j], uy[j], rho[j], rho_prev[j], evaporated[j], back,
                                       Directed ? gamma_row[j] : gamma, Directed ? varsigma_row[j] : varsigma);
        t.hinder[j] = s.hinder;
        t.kept[j] = s.kept;
        t.gained[j] = s.gained;
        t.cx0[j] = s.cx0;
        t.cy0[j] = s.cy0;
        t.bx[j] = s.bx;
        t.by[j] = s.by;
        t.tx[j] = s.tx;
        t.ty[j] = s.ty;
        far |= s.far;
        t.left[j] = s.left;
        t.up[j] = s.up;
        t.mode[j] = s.mode;
        newly_wet |= s.mode == kNewlyWet;
    }
    t.newly_wet = newly_wet != 0;
    // The window reads x-1..x+1 and y-1..y+1: in the canvas, or padded as dry.
    t.local = !far && (rho_rows || (x0 >= 1 && x0 + n <= width - 1 && y >= 1 && y <= height - 2));
    if (rho_rows && !t.local)
        return;
    if (t.local) {
        const Window w = rho_rows ? Window{{rho_rows[0] + x0, rho_rows[1] + x0, rho_rows[2] + x0}}
                                  : Window{{st.rho.row(y - 1) + x0, st.rho.row(y) + x0, st.rho.row(y + 1) + x0}};
#pragma GCC ivdep
        for (int j = 0; j < n; ++j) {
            const SiteWeights sw = local_weights(t.bx[j], t.by[j], t.tx[j], t.ty[j], t.cx0[j], t.cy0[j],
                                                 [&](int k) { return w.corner(k, j, t.left[j], t.up[j]); });
            for (int k = 0; k < 4; ++k)
                t.weight[k][j] = sw.weight[k];
            t.total[j] = sw.total;
            t.usable[j] = sw.usable;
        }
        return;
    }
    const std::int32_t stride = std::int32_t(st.rho.stride());
    const float* rho_base = st.rho.row(0);
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        float total = 0.f;
        int near_dry = 0;
        // (bitwise & and |, not && and ||, and k a constant: unrolled())
        auto corner = [&](auto k_) __attribute__((always_inline)) {
            constexpr int k = decltype(k_)::value;
            const int gx = t.cx0[j] + (k & 1), gy = t.cy0[j] + (k >> 1);
            const int inside = (gx >= 0) & (gy >= 0) & (gx < width) & (gy < height);
            const int sx = std::min(std::max(gx, 0), width - 1), sy = std::min(std::max(gy, 0), height - 1);
            const std::int32_t at = sy * stride + sx;
            const float corner_rho = rho_base[at];  // (at is clamped: always a real site)
            const int wet = inside & (corner_rho > 0.f);
            const float wx = (k & 1) ? t.tx[j] : 1.f - t.tx[j];
            const float wy = (k >> 1) ? t.ty[j] : 1.f - t.ty[j];
            const float w = select(wet != 0, wx * wy * corner_rho, 0.f);
            const int near = (std::fabs(t.bx[j] - float(gx)) < 0.5f) & (std::fabs(t.by[j] - float(gy)) < 0.5f);
            near_dry |= (1 - wet) & near;
            t.offset[k][j] = at;
            t.weight[k][j] = w;
            total += w;
        };
        unrolled<4>(corner);
        t.total[j] = total;
        t.usable[j] = (1 - near_dry) & (total > 0.f);
    }
}

/// Eq. 15's result for one block of one constituent; `corner(k, j)` gives corner k's
/// pigment of site j.
template <typename Corner>
[[gnu::always_inline]] inline void blend_block(const Traces& t, const float* own_row, float* out, int n, Corner&& corner)
{
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const float own = own_row[j];
        float sum = 0.f;
        for (int k = 0; k < 4; ++k)
            sum += select(t.weight[k][j] > 0.f, t.weight[k][j] * corner(k, j), 0.f);
        const float traced = select(t.usable[j] != 0, sum / t.total[j], own);
        out[j] = select(t.mode[j] == kTraced,
                        lerpf(traced, own, t.hinder[j]) * t.kept[j] + traced * (1.f - t.hinder[j]) * t.gained[j], own);
    }
}

/// Whether any of n sites holds water (rho > 0): else advection keeps them all, and a
/// block of a dry tile next to a wet one (the tiles that run around a stroke) costs
/// a copy.
[[gnu::always_inline]] inline bool any_wet(const float* rho, int n)
{
    int wet = 0;
    for (int j = 0; j < n; ++j)
        wet |= rho[j] > 0.f;
    return wet != 0;
}

/// Eq. 14 for the few sites of a block wet for the first time: the pigment of the
/// water that streamed in, weighted by its distributions (f_0 brought none).
/// `before(c, sx, sy)`: constituent c at a neighbour before advection; `out(c)`: the
/// row of c that advection writes.
template <typename Before, typename Out>
void newly_wet(const State& st, const Traces& t, int y, int b0, int n, Before&& before, Out&& out)
{
    const int nc = st.channels.count(), width = st.width(), height = st.height();
    for (int j = 0; j < n && t.newly_wet; ++j) {
        if (t.mode[j] != kNewlyWet)
            continue;
        const int x = b0 + j;
        const float rho = st.rho.row(y)[x];
        for (int c = 0; c < nc; ++c) {
            float sum = 0.f;
            for (int i = 1; i < d2q9::q; ++i) {
                const int sx = x - d2q9::ex[i], sy = y - d2q9::ey[i];
                if (sx >= 0 && sy >= 0 && sx < width && sy < height)
                    sum += st.f[i].row(y)[x] * before(c, sx, sy);
            }
            out(c)[x] = std::max(sum / rho, 0.f);
        }
    }
}

}  // namespace

INKPLAY_VECTOR_CLONES
void advect(const State& st, const InkParams& p, Scratch& scratch, Tile tile)
{
    if (st.periodic) {  // wrapping corners: the plain phase (tests and tileable paper only)
        sim::advect(st, p, scratch, tile);
        return;
    }
    const int nc = st.channels.count();
    Traces t;
    for (int y = tile.y0; y < tile.y1; ++y) {
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            if (p.hindrance_rows)
                trace_block<true>(st, p, y, b0, n, t);
            else
                trace_block<false>(st, p, y, b0, n, t);
            for (int c = 0; c < nc; ++c) {
                const Plane& pf = st.pf[c];
                const float* own_row = pf.row(y) + b0;
                float* out = scratch.pf[c].row(y) + b0;
                if (t.local) {
                    const Window w{{pf.row(y - 1) + b0, own_row, pf.row(y + 1) + b0}};
                    blend_block(t, own_row, out, n, [&](int k, int j) { return w.corner(k, j, t.left[j], t.up[j]); });
                } else {
                    const float* base = pf.row(0);
                    blend_block(t, own_row, out, n, [&](int k, int j) { return base[t.offset[k][j]]; });
                }
            }
            newly_wet(st, t, y, b0, n, [&](int c, int sx, int sy) { return st.pf[c].row(sy)[sx]; },
                      [&](int c) { return scratch.pf[c].row(y); });
        }
    }
}

}  // namespace inkplay::sim::fast

namespace inkplay::sim::fast {

bool can_advect_in_place(const InkParams& p, bool periodic)
{
    // Stored velocities never exceed speedScale x the lattice clamp, so a back trace
    // moves at most this far per axis; below one site (with a margin for rounding)
    // every corner is a neighbour. (Defaults: 2.5 x 1.85 x 0.15 = 0.69.)
    // (directed per site: the largest speedScale anywhere, SitePlanes)
    const double reach =
        double(p.pf_back_distribution) * double(std::max(p.speed_scale, p.speed_scale_most)) * double(kMaxLatticeSpeed);
    return !periodic && reach < 0.99;
}

namespace {

/// The old (not yet advected) flow pigment, planes 0 .. nc-1, and rho, plane nc, of
/// rows y-1, y, y+1 around one block, indexed by x for x0-1 <= x <= x0+n: the
/// planes' own rows where that window lies inside the canvas; at the canvas' edge,
/// copies with zeros outside it (outside counts as dry, as in the plain trace).
class OldWindow {
public:
    explicit OldWindow(int planes) : m_planes(planes)
    {
        thread_local std::vector<const float*> rows;  // kept between calls: no allocation per block
        thread_local std::vector<float> padded;
        rows.resize(3 * size_t(planes));
        padded.resize(3 * size_t(planes) * (kBlock + 2));
        m_rows = rows.data();
        m_padded = padded.data();
    }
    void at(const State& st, int y, int x0, int n)
    {
        const int nc = m_planes - 1, width = st.width(), height = st.height();
        auto plane = [&](int c) -> const Plane& { return c == nc ? st.rho : st.pf[c]; };
        const bool inside = x0 >= 1 && x0 + n <= width - 1 && y >= 1 && y <= height - 2;
        for (int c = 0; c < m_planes; ++c)
            for (int offset = -1; offset <= 1; ++offset) {
                const int yy = y + offset;
                const float*& row = m_rows[size_t(c) * 3 + size_t(offset + 1)];
                if (inside) {
                    row = plane(c).row(yy);
                    continue;
                }
                float* copy = m_padded + (size_t(c) * 3 + size_t(offset + 1)) * (kBlock + 2) - (x0 - 1);
                const int a = std::max(x0 - 1, 0), b = std::min(x0 + n + 1, width);
                std::fill(copy + x0 - 1, copy + x0 + n + 1, 0.f);
                if (yy >= 0 && yy < height)
                    std::copy(plane(c).row(yy) + a, plane(c).row(yy) + b, copy + a);
                row = copy;
            }
    }
    /// Row `offset` (-1, 0 or +1) from the row being advected; plane nc is rho.
    const float* row(int offset, int plane) const { return m_rows[size_t(plane) * 3 + size_t(offset + 1)]; }

private:
    int m_planes;
    const float** m_rows;
    float* m_padded;
};

/// trace_block (rho from the window) and blend_block for every constituent of a
/// block in one loop, for NC constituents known when compiling: a site's trace and
/// weights stay in registers for all of its constituents instead of going through
/// Traces between passes. Fills in t.mode, t.newly_wet and t.local only.
template <int NC, bool Directed>
[[gnu::always_inline]] inline void advect_block(const State& st, const InkParams& p, int y, int x0, int n,
                                                const OldWindow& old, float* const* out, Traces& t)
{
    const float* rho = st.rho.row(y) + x0;
    const float* rho_prev = st.rho_prev.row(y) + x0;
    const float* evaporated = st.evaporated.row(y) + x0;
    const float* ux = st.ux.row(y) + x0;
    const float* uy = st.uy.row(y) + x0;
    const float back = p.pf_back_distribution, gamma = p.gamma, varsigma = p.varsigma;
    const float* gamma_row = nullptr;
    const float* varsigma_row = nullptr;
    if constexpr (Directed) {
        const HindranceRows rows(st, p, y, x0);
        gamma_row = rows.gamma, varsigma_row = rows.varsigma;
    }
    const Window rho_window{{old.row(-1, NC) + x0, old.row(0, NC) + x0, old.row(1, NC) + x0}};
    Window pigment[NC];
    float* result[NC];
    for (int c = 0; c < NC; ++c) {
        pigment[c] = Window{{old.row(-1, c) + x0, old.row(0, c) + x0, old.row(1, c) + x0}};
        result[c] = out[c] + x0;
    }
    int far = 0, newly_wet = 0;
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const SiteTrace s = trace_site(x0 + j, y, ux[j], uy[j], rho[j], rho_prev[j], evaporated[j], back,
                                       Directed ? gamma_row[j] : gamma, Directed ? varsigma_row[j] : varsigma);
        far |= s.far;
        newly_wet |= s.mode == kNewlyWet;
        t.mode[j] = s.mode;
        const SiteWeights w = local_weights(s.bx, s.by, s.tx, s.ty, s.cx0, s.cy0, [&](int k) __attribute__((always_inline)) {
            return rho_window.corner(k, j, s.left, s.up);
        });
        each_constituent<NC>([&](auto c) __attribute__((always_inline)) {
            const Window& window = pigment[c];
            result[c][j] = blend_site(w, s.mode, s.hinder, s.kept, s.gained, window.rows[1][j],
                                      [&](int k) __attribute__((always_inline)) {
                return window.corner(k, j, s.left, s.up);
            });
        });
    }
    t.newly_wet = newly_wet != 0;
    t.local = !far;
}

}  // namespace

INKPLAY_VECTOR_CLONES
void advect_fixture_in_place(State& st, const InkParams& p, const TileRow& row, std::vector<Plane>& edges)
{
    const int nc = st.channels.count(), width = st.width();
    const int y0 = row.tiles[0].y0, y1 = row.tiles[0].y1;
    // Two rows of results, indexed by x, for the interior rows.
    thread_local std::vector<float> held;
    held.resize(2 * size_t(nc) * size_t(width));
    auto result = [&](int y, int c) -> float* {
        if (y == y0)
            return edges[c].row(2 * row.ty);
        if (y == y1 - 1)
            return edges[c].row(2 * row.ty + 1);
        return held.data() + (size_t(y & 1) * nc + size_t(c)) * size_t(width);
    };
    std::vector<const float*> in(nc);
    std::vector<float*> out(nc);
    OldWindow old(nc + 1);
    Traces t;
    for (int y = y0; y < y1; ++y) {
        for (const Tile& tile : row.tiles)
            for (int b0 = tile.x0, n = 0; b0 < tile.x1; b0 += n) {
                n = std::min(kBlock, tile.x1 - b0);
                // The canvas' first and last kEdge sites in blocks of their own: only
                // those read from padded copies.
                if (b0 == 0)
                    n = std::min(n, kEdge);
                else if (b0 + n == width && n > kEdge)
                    n -= kEdge;
                if (!any_wet(st.rho.row(y) + b0, n)) {  // every site kept (kKeep): its old pigment
                    for (int c = 0; c < nc; ++c)
                        std::copy(st.pf[c].row(y) + b0, st.pf[c].row(y) + b0 + n, result(y, c) + b0);
                    continue;
                }
                old.at(st, y, b0, n);
                if (nc == kDefaultConstituents || nc == kPaletteConstituents) {
                    for (int c = 0; c < nc; ++c)
                        out[c] = result(y, c);
                    float* const* to = out.data();
                    if (nc == kDefaultConstituents)
                        p.hindrance_rows ? advect_block<kDefaultConstituents, true>(st, p, y, b0, n, old, to, t)
                                         : advect_block<kDefaultConstituents, false>(st, p, y, b0, n, old, to, t);
                    else
                        p.hindrance_rows ? advect_block<kPaletteConstituents, true>(st, p, y, b0, n, old, to, t)
                                         : advect_block<kPaletteConstituents, false>(st, p, y, b0, n, old, to, t);
                } else {
                    const float* rho_rows[3] = {old.row(-1, nc), old.row(0, nc), old.row(1, nc)};
                    if (p.hindrance_rows)
                        trace_block<true>(st, p, y, b0, n, t, rho_rows);
                    else
                        trace_block<false>(st, p, y, b0, n, t, rho_rows);
                    for (int c = 0; c < nc && t.local; ++c) {
                        const Window w{{old.row(-1, c) + b0, old.row(0, c) + b0, old.row(1, c) + b0}};
                        blend_block(t, w.rows[1], result(y, c) + b0, n,
                                    [&](int k, int j) { return w.corner(k, j, t.left[j], t.up[j]); });
                    }
                }
                if (!t.local)
                    throw Error(ErrorKind::internal, "advection: a back trace reached beyond its neighbours");
                newly_wet(st, t, y, b0, n, [&](int c, int sx, int sy) { return old.row(sy - y, c)[sx]; },
                          [&](int c) { return result(y, c); });
            }
        // Row y-1's old pigment has been read for the last time: its fixture, from
        // the held result into the planes (an interior row only).
        const int done = y - 1;
        if (done > y0) {
            for (int c = 0; c < nc; ++c) {
                in[c] = result(done, c);
                out[c] = st.pf[c].row(done);
            }
            for (const Tile& tile : row.tiles)
                fixture_row(st, p, done, tile.x0, tile.x1, in.data(), out.data());
        }
    }
}

void fixture_kept_rows(State& st, const InkParams& p, const TileRow& row, std::vector<Plane>& edges)
{
    const int nc = st.channels.count();
    const int y0 = row.tiles[0].y0, y1 = row.tiles[0].y1;
    std::vector<const float*> in(nc);
    std::vector<float*> out(nc);
    for (int k = 0; k < 2; ++k) {
        const int y = k == 0 ? y0 : y1 - 1;
        if (k == 1 && y == y0)
            break;  // a tile row of one row
        for (int c = 0; c < nc; ++c) {
            in[c] = edges[c].row(2 * row.ty + k);
            out[c] = st.pf[c].row(y);
        }
        for (const Tile& tile : row.tiles)
            fixture_row(st, p, y, tile.x0, tile.x1, in.data(), out.data());
    }
}

}  // namespace inkplay::sim::fast
