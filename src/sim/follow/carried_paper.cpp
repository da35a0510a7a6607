#include "sim/follow/carried_paper.h"

#include "common/error.h"
#include "image/vector_clones.h"
#include "sim/math.h"
#include "sim/plane_sums.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace inkplay::sim {

namespace {

/// Where a texture repeating every `w` sites is read at `p`: the texel left of it, the
/// one right of it (wrapped), and the fraction between them. Integer coordinates give
/// the texel itself.
struct Tap {
    int lo, hi;
    float f;
};
inline Tap periodic_tap(float p, int w, float inv_w)
{
    const float floor_p = std::floor(p);
    // The remainder in floats (integers well inside 2^24: exact), off by at most one
    // period where floor_p / w rounds across an integer.
    int i = int(floor_p - float(w) * std::floor(floor_p * inv_w));
    i -= i >= w ? w : 0;
    i += i < 0 ? w : 0;
    return {i, i + 1 == w ? 0 : i + 1, p - floor_p};
}

inline float sample(const Plane& t, const Tap& x, const Tap& y)
{
    const float a = t.at(x.lo, y.lo), b = t.at(x.hi, y.lo), c = t.at(x.lo, y.hi), d = t.at(x.hi, y.hi);
    const float top = a + x.f * (b - a), bottom = c + x.f * (d - c);
    return top + y.f * (bottom - top);
}

/// Whether one of a row's n values is above `threshold`.
INKPLAY_VECTOR_CLONES
bool row_above(const float* row, int n, float threshold)
{
    int above = 0;
    for (int x = 0; x < n; ++x)
        above |= int(row[x] > threshold);
    return above != 0;
}

/// Whether some value of `p` is above `threshold` (rows in parallel, each without a
/// branch a site: it vectorises; most calls find none and read every row anyway).
bool any_above(const Plane& p, float threshold)
{
    std::vector<std::uint8_t> rows(size_t(p.height()), 0);
    parallel_for_index(rows.size(), [&](size_t y) { rows[y] = row_above(p.row(int(y)), p.width(), threshold); });
    return std::any_of(rows.begin(), rows.end(), [](std::uint8_t above) { return above != 0; });
}

bool any_above_zero(const Plane& p)
{
    return any_above(p, 0.f);
}

/// The taps of one site: where its four neighbours are in the (periodic) textures
/// (periodic_tap and sample written out so that the loop vectorises), and the fractions.
[[gnu::always_inline]] inline void paper_taps(float px, float py, int tw, int th, float inv_tw, float inv_th,
                                              std::int32_t stride, std::int32_t& ia, std::int32_t& ib, std::int32_t& ic,
                                              std::int32_t& id, float& f, float& g)
{
    const float fx0 = std::floor(px), fy0 = std::floor(py);
    int x0 = int(fx0 - float(tw) * std::floor(fx0 * inv_tw)), y0 = int(fy0 - float(th) * std::floor(fy0 * inv_th));
    x0 -= x0 >= tw ? tw : 0;
    x0 += x0 < 0 ? tw : 0;
    y0 -= y0 >= th ? th : 0;
    y0 += y0 < 0 ? th : 0;
    const int x1 = x0 + 1 == tw ? 0 : x0 + 1, y1 = y0 + 1 == th ? 0 : y0 + 1;
    f = px - fx0;
    g = py - fy0;
    ia = y0 * stride + x0, ib = y0 * stride + x1, ic = y1 * stride + x0, id = y1 * stride + x1;
}

[[gnu::always_inline]] inline float bilinear(float a, float b, float c, float d, float f, float g)
{
    const float top = a + f * (b - a), bottom = c + f * (d - c);
    return top + g * (bottom - top);
}

/// Sites of a row sample_row takes at a time (their taps in arrays on the stack; each
/// block's end also ends a run).
constexpr int kSampleBlock = 512;

/// Site k of a run whose taps lie side by side: each texture's four neighbours are
/// `a[t][k]`, the one after it and the two a row below.
[[gnu::always_inline]] inline void sample_side_by_side(const float* const a[4], std::int32_t stride, const float* f,
                                                       const float* g, float* const o[4], int k)
{
    unrolled<4>([&](auto t) __attribute__((always_inline)) {
        o[t][k] = bilinear(a[t][k], a[t][k + 1], a[t][k + stride], a[t][k + stride + 1], f[k], g[k]);
    });
}

/// The four textures sampled along a row at the coordinates (px, py): bilinear,
/// periodic; the taps found once for all four (each texture's value is what sampling
/// it alone gives, bit for bit). Carried paper coordinates move together, so a row's
/// sites mostly read side by side: runs whose taps follow on from each other (no wrap
/// between) load their neighbours as vectors, the rest gather them one by one. The same
/// arithmetic either way. The runs are found as the sampler's are (Sampler::find_runs):
/// two flags a site set in vectorised loops, then each run's end by memchr; a run's
/// last sites are one vector ending at its end (run_vectors), not a scalar tail (a
/// zooming camera's paper breaks rows into runs of a few dozen sites).
INKPLAY_VECTOR_CLONES
void sample_row(const float* const texture[4], std::int32_t stride, int tw, int th, const float* px, const float* py,
                float* const out[4], int width)
{
    const float inv_tw = 1.f / float(tw), inv_th = 1.f / float(th);
    for (int b0 = 0; b0 < width; b0 += kSampleBlock) {
        const int n = std::min(kSampleBlock, width - b0);
        std::int32_t ia[kSampleBlock], ib[kSampleBlock], ic[kSampleBlock], id[kSampleBlock];
        float f[kSampleBlock], g[kSampleBlock];
        // `pair[k]`: site k's taps lie side by side (right and below, no wrap between);
        // `more[k]`: and they follow on from site k - 1's. A last flag past the block
        // ends any run there.
        std::uint8_t pair[kSampleBlock + 1], more[kSampleBlock + 1];
#pragma GCC ivdep
        for (int j = 0; j < n; ++j)
            paper_taps(px[b0 + j], py[b0 + j], tw, th, inv_tw, inv_th, stride, ia[j], ib[j], ic[j], id[j], f[j], g[j]);
#pragma GCC ivdep
        for (int k = 0; k < n; ++k)
            pair[k] = std::uint8_t(int(ib[k] == ia[k] + 1) & int(ic[k] == ia[k] + stride)); // (then id = ic + 1)
        more[0] = 0;
#pragma GCC ivdep
        for (int k = 1; k < n; ++k)
            more[k] = std::uint8_t(int(pair[k]) & int(ia[k] == ia[k - 1] + 1));
        pair[n] = 1;
        more[n] = 0;
        float* const o[4] = {out[0] + b0, out[1] + b0, out[2] + b0, out[3] + b0};
        for (int j = 0; j < n;) {
            // A run of sites side by side goes on while `more` is 1; gathered sites go up
            // to the next site whose taps are side by side.
            const bool side_by_side = pair[j] != 0;
            const std::uint8_t* flags = side_by_side ? more : pair;
            const void* stop = std::memchr(flags + j + 1, side_by_side ? 0 : 1, size_t(n - j));
            const int end = int(static_cast<const std::uint8_t*>(stop) - flags);
            if (side_by_side) {
                const std::int32_t base = ia[j] - j;
                const float* const a[4] = {texture[0] + base, texture[1] + base, texture[2] + base, texture[3] + base};
                for (const float* t : a)
                    prefetch_two_rows_below(t, j, end, stride);
                const RunVectors v = run_vectors(j, end);
#pragma GCC ivdep
                for (int k = j; k < v.end; ++k)
                    sample_side_by_side(a, stride, f, g, o, k);
#pragma GCC ivdep
                for (int k = v.tail; k < end; ++k)
                    sample_side_by_side(a, stride, f, g, o, k);
            } else {
#pragma GCC ivdep
                for (int k = j; k < end; ++k)
                    unrolled<4>([&](auto t) __attribute__((always_inline)) {
                        const float* tex = texture[t];
                        o[t][k] = bilinear(tex[ia[k]], tex[ib[k]], tex[ic[k]], tex[id[k]], f[k], g[k]);
                    });
            }
            j = end;
        }
    }
}

} // namespace

void sample_paper(const Carried& c, const PaperTextures& paper, const std::array<Plane*, 4>& target)
{
    const Plane* source[4] = {&paper.grain, &paper.alum, &paper.pinning, &paper.relief};
    const int tw = paper.grain.width(), th = paper.grain.height(), width = c.paper_x.width();
    for (const Plane* t : source)
        if (t->width() != tw || t->height() != th || t->stride() != paper.grain.stride())
            throw Error(ErrorKind::internal, "the paper's textures differ in size");
    const float* const texture[4] = {source[0]->row(0), source[1]->row(0), source[2]->row(0), source[3]->row(0)};
    parallel_for_index(size_t(c.paper_x.height()), [&](size_t yi) {
        const int y = int(yi);
        float* const out[4] = {target[0]->row(y), target[1]->row(y), target[2]->row(y), target[3]->row(y)};
        sample_row(texture, std::int32_t(paper.grain.stride()), tw, th, c.paper_x.row(y), c.paper_y.row(y), out, width);
    });
    if (!any_above_zero(c.fade))
        return;
    float mean[4];
    for (int t = 0; t < 4; ++t)
        mean[t] = float(mean_of(*source[t]));
    const float inv_tw = 1.f / float(tw), inv_th = 1.f / float(th);
    parallel_for_index(size_t(c.fade.height()), [&](size_t yi) {
        const int y = int(yi);
        for (int x = 0; x < width; ++x) {
            const float fade = c.fade.at(x, y);
            if (!(fade > 0.f))
                continue;
            const Tap nx = periodic_tap(c.next_x.at(x, y), tw, inv_tw),
                      ny = periodic_tap(c.next_y.at(x, y), th, inv_th);
            const float keep = std::sqrt(1.f - fade), come = std::sqrt(fade);
            for (int t = 0; t < 4; ++t) {
                const float v = target[t]->at(x, y), fresh = sample(*source[t], nx, ny);
                target[t]->at(x, y) = std::clamp(mean[t] + (v - mean[t]) * keep + (fresh - mean[t]) * come, 0.f, 1.f);
            }
        }
    });
}

namespace {

/// How far a one-sided difference (dx, dy) is from the scale k: the larger of
/// |d|^2 / k^2 and its inverse (no square root, no logarithm: only compared). Both
/// sides computed, then chosen: branch-free, so that the rows vectorise.
[[gnu::always_inline]] inline float distortion(float dx, float dy, float scale2)
{
    const float length2 = dx * dx + dy * dy;
    const float over = length2 / scale2, under = scale2 / (length2 < 1e-30f ? 1e-30f : length2);
    return length2 > scale2 ? over : under;
}

/// The singular values' stretch (paper_stretch), branch-free.
[[gnu::always_inline]] inline float stretch_of(float dxdx, float dxdy, float dydx, float dydy, float scale)
{
    // Singular values of [[dxdx, dxdy], [dydx, dydy]] in closed form.
    const float e = 0.5f * (dxdx + dydy), f = 0.5f * (dxdx - dydy);
    const float g = 0.5f * (dydx + dxdy), hh = 0.5f * (dydx - dxdy);
    const float q = std::sqrt(e * e + hh * hh), r = std::sqrt(f * f + g * g);
    const float s1 = q + r, s2 = std::fabs(q - r);
    const float stretched = s1 / scale, squeezed = s2 > 0.f ? scale / s2 : 1e30f;
    const float v = (stretched < squeezed ? squeezed : stretched) - 1.f; // (std::max's choice)
    return (scale > 0.f) & !(s1 > 4.f * scale) ? v : 0.f;
}

/// The stretch at one site of a row: each derivative the less distorted of the two
/// one-sided differences (`lo` -> lo + 1 and lo + 1 -> lo + 2 along the row; rows 0 -> 1
/// and 1 -> 2 down).
[[gnu::always_inline]] inline float stretch_at(const float* const rows_x[3], const float* const rows_y[3],
                                               const float* px, const float* py, int x, int lo, float scale,
                                               float scale2)
{
    const float bx = px[lo + 1] - px[lo], by = py[lo + 1] - py[lo];
    const float fx = px[lo + 2] - px[lo + 1], fy = py[lo + 2] - py[lo + 1];
    const bool forward = distortion(fx, fy, scale2) <= distortion(bx, by, scale2);
    const float ax = forward ? fx : bx, ay = forward ? fy : by;
    const float ux = rows_x[1][x] - rows_x[0][x], uy = rows_y[1][x] - rows_y[0][x];
    const float gx = rows_x[2][x] - rows_x[1][x], gy = rows_y[2][x] - rows_y[1][x];
    const bool down = distortion(gx, gy, scale2) <= distortion(ux, uy, scale2);
    const float cx = down ? gx : ux, cy = down ? gy : uy;
    return stretch_of(ax, cx, ay, cy, scale);
}

/// paper_stretch of row y (at the canvas' edge, the difference there and the next one
/// in: a seam at the edge must not count as a stretch either). `rows_x`/`rows_y` are
/// the coordinate rows lo, lo + 1, lo + 2 with lo = clamp(y - 1, 0, h - 3); w >= 3.
INKPLAY_VECTOR_CLONES
void stretch_row(const float* const rows_x[3], const float* const rows_y[3], int y_in_rows, float* out, int w,
                 float scale)
{
    const float scale2 = scale * scale;
    const float *px = rows_x[y_in_rows], *py = rows_y[y_in_rows];
    out[0] = stretch_at(rows_x, rows_y, px, py, 0, 0, scale, scale2);
#pragma GCC ivdep
    for (int x = 1; x < w - 1; ++x)
        out[x] = stretch_at(rows_x, rows_y, px, py, x, x - 1, scale, scale2);
    out[w - 1] = stretch_at(rows_x, rows_y, px, py, w - 1, w - 3, scale, scale2);
}

/// Where a frame's paper is stretched too far, fresh paper (the still world's) starts
/// to fade in; where it is fading in, it goes on, and once it is all there it is the
/// paper. `was_fading`: some site was fading in before this frame (else the fresh
/// paper's coordinates are stale, carry_coordinates, and become the paper's own when a
/// first site starts to fade).
void regenerate(State& st, const CarryRules& rules, Plane& stretch, bool was_fading)
{
    Carried& c = *st.carried;
    const Affine& world = c.world;
    const float scale = float(std::sqrt(std::fabs(world.m[1] * world.m[5] - world.m[2] * world.m[4])));
    const int w = st.width(), h = st.height();
    // Each derivative from the one-sided difference, forward or back, that is less
    // distorted: inside a region both agree; at a seam, where paper from two places
    // meets (a moving thing's edge, the fresh paper that came into view), the side
    // across it is the jump between the two, not a stretch of either.
    if (w < 3 || h < 3) {
        stretch.zero(); // (too small to tell a stretch from a seam)
    } else {
        parallel_for_index(size_t(h), [&](size_t yi) {
            const int y = int(yi), lo = std::clamp(y - 1, 0, h - 3);
            const float* rows_x[3] = {c.paper_x.row(lo), c.paper_x.row(lo + 1), c.paper_x.row(lo + 2)};
            const float* rows_y[3] = {c.paper_y.row(lo), c.paper_y.row(lo + 1), c.paper_y.row(lo + 2)};
            stretch_row(rows_x, rows_y, y - lo, stretch.row(y), w, scale);
        });
    }
    if (!was_fading && any_above(stretch, rules.stretch)) {
        c.next_x = c.paper_x;
        c.next_y = c.paper_y;
    }
    const float step = 1.f / float(std::max(rules.regenerate_frames, 1));
    parallel_for_index(size_t(h), [&](size_t yi) {
        const int y = int(yi);
        if (!row_above(c.fade.row(y), w, 0.f) && !row_above(stretch.row(y), w, rules.stretch))
            return; // (most rows: nothing fades, nothing starts to)
        for (int x = 0; x < w; ++x) {
            float& fade = c.fade.at(x, y);
            if (fade > 0.f) {
                fade += step;
                if (fade >= 1.f) {
                    c.paper_x.at(x, y) = c.next_x.at(x, y);
                    c.paper_y.at(x, y) = c.next_y.at(x, y);
                    fade = 0.f;
                }
            } else if (stretch.at(x, y) > rules.stretch) {
                c.next_x.at(x, y) = float(world.x(x, y));
                c.next_y.at(x, y) = float(world.y(x, y));
                fade = step;
            }
        }
    });
}

/// 1 at the sites of a row that carry nothing or read from past the canvas' last sites
/// (carry_coordinates gives them the still world's paper), else 0; branch-free: it
/// vectorises.
INKPLAY_VECTOR_CLONES
void mark_uncarried(const std::int32_t* at, const std::uint8_t* next, int width, std::uint8_t* flags)
{
#pragma GCC ivdep
    for (int x = 0; x < width; ++x)
        flags[x] = std::uint8_t(int(at[x] < 0) | int((next[x] & Sampler::kPastTheEdge) != 0));
}

/// Each carried coordinate plane warped with the content; sites with nothing to carry
/// (fresh), and those whose source lies past the canvas' last sites (where the ink is
/// read from the edge, but coordinates read so would squeeze the paper), get the still
/// world's paper. Returns whether some site is fading in.
bool carry_coordinates(Carried& c, const Sampler& s, std::vector<Plane>& scratch)
{
    const Affine& world = c.world;
    // Where no fresh paper is fading in, the fade stays 0 (a warp of zeros) and the fresh
    // paper's coordinates are read nowhere: they are left as they are (stale) until a
    // site starts to fade, when they become the paper's own (regenerate): each fade
    // ends with paper = next, and while some site fades both are carried alike.
    const bool fading = any_above_zero(c.fade);
    std::vector<Plane*> planes = {&c.paper_x, &c.paper_y};
    if (fading)
        planes.insert(planes.end(), {&c.next_x, &c.next_y, &c.fade});
    if (scratch.size() < planes.size())
        throw Error(ErrorKind::internal, "the carry's scratch holds fewer planes than the paper's coordinates");
    // All in one warp (the sampler's rows read once for them), then swapped in.
    std::vector<WarpJob> jobs;
    for (size_t i = 0; i < planes.size(); ++i)
        jobs.push_back({planes[i], &scratch[i]});
    warp(jobs, s);
    for (size_t i = 0; i < planes.size(); ++i)
        std::swap(*planes[i], scratch[i]);
    // The coordinates of sites with nothing carried: the still world's. (A few sites a
    // row, found by memchr in the row's flags.)
    const int coordinates = fading ? 4 : 2;  // (x, y pairs; not the fade)
    const int width = c.paper_x.width();
    parallel_for_index(size_t(c.paper_x.height()), [&](size_t yi) {
        const int y = int(yi);
        thread_local std::vector<std::uint8_t> flags;
        flags.resize(size_t(width));
        mark_uncarried(s.at.row(y), s.next.row(y), width, flags.data());
        const std::uint8_t* first = flags.data();
        for (const void* p = std::memchr(first, 1, size_t(width)); p;) {
            const int x = int(static_cast<const std::uint8_t*>(p) - first);
            for (int k = 0; k < coordinates; ++k)
                planes[size_t(k)]->at(x, y) = float(k % 2 == 0 ? world.x(x, y) : world.y(x, y));
            p = x + 1 < width ? std::memchr(first + x + 1, 1, size_t(width - x - 1)) : nullptr;
        }
    });
    return fading;
}

} // namespace

float paper_stretch(float dxdx, float dxdy, float dydx, float dydy, float scale)
{
    return stretch_of(dxdx, dxdy, dydx, dydy, scale);
}

void carry_paper(State& st, const Carry& carry, const CarryRules& rules, const Sampler& s, std::vector<Plane>& scratch)
{
    Carried& c = *st.carried;
    c.world = c.world.after(carry.camera);
    switch (rules.paper) {
    case PaperFollow::screen:
        return; // the paper stays where it is: its planes are as they were
    case PaperFollow::camera:
        parallel_for_index(size_t(st.height()), [&](size_t yi) {
            const int y = int(yi);
            for (int x = 0; x < st.width(); ++x) {
                c.paper_x.at(x, y) = float(c.world.x(x, y));
                c.paper_y.at(x, y) = float(c.world.y(x, y));
            }
        });
        break;
    case PaperFollow::content:
        regenerate(st, rules, scratch[0], carry_coordinates(c, s, scratch));
        break;
    }
    sample_paper(c, c.source, {&st.grain, &st.alum, &st.pinning, &st.relief});
}

} // namespace inkplay::sim
