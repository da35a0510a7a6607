#include "anchor_lbm.h"

#include "image/vector_clones.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>

namespace inkplay::bench {

namespace {

// D2Q9 (thesis 4.1): rest, N, E, S, W, NE, SE, SW, NW; image rows grow downwards.
constexpr int kQ = 9;
constexpr int kEx[kQ] = {0, 0, 1, 0, -1, 1, 1, -1, -1};
constexpr int kEy[kQ] = {0, -1, 0, 1, 0, -1, 1, 1, -1};
constexpr int kOpposite[kQ] = {0, 3, 4, 1, 2, 7, 8, 5, 6};
constexpr float kWeight[kQ] = {4.f / 9, 1.f / 9, 1.f / 9, 1.f / 9, 1.f / 9, 1.f / 36, 1.f / 36, 1.f / 36, 1.f / 36};

[[gnu::always_inline]] inline float pick(bool c, float a, float b)
{
    const std::uint32_t m = 0u - std::uint32_t(c);
    return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & m) | (std::bit_cast<std::uint32_t>(b) & ~m));
}

[[gnu::always_inline]] inline void clamp_speed(float& ux, float& uy, float limit)
{
    const float speed2 = ux * ux + uy * uy;
    const float k = speed2 > limit * limit ? limit / std::sqrt(speed2) : 1.f;
    ux *= k;
    uy *= k;
}

/// ρ and the momentum, the lattice's zero terms left out (a product with 0 is not
/// folded away by the compiler: 0 x NaN, the sign of 0).
[[gnu::always_inline]] inline void moments(const float* f, float& rho, float& mx, float& my)
{
    rho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
    mx = (f[2] + f[5] + f[6]) - (f[4] + f[7] + f[8]);
    my = (f[3] + f[6] + f[7]) - (f[1] + f[5] + f[8]);
}

/// BGK with the ψ fade (eq. 12) and ω faded toward 1 as ψ falls; a dry site as it was.
/// e_i . u from four sums, once each (N -uy, E ux, S uy, W -ux, NE ux - uy, SE ux + uy,
/// SW uy - ux, NW -(ux + uy)).
[[gnu::always_inline]] inline void collide(float* f, const AnchorParams& p)
{
    float rho, mx, my;
    moments(f, rho, mx, my);
    float ux = mx / p.rho0, uy = my / p.rho0;
    clamp_speed(ux, uy, p.speed_limit);
    const float t = std::min(std::max(rho / p.alpha, 0.f), 1.f);
    const float psi = t * t * (3.f - 2.f * t);
    const float rho0_psi = p.rho0 * psi;
    const float low = std::min(p.omega, 1.f);
    const float omega = low + (p.omega - low) * psi;
    const float u2 = 1.5f * (ux * ux + uy * uy);
    const float sum = ux + uy, difference = ux - uy;
    const float eu[kQ] = {0.f, -uy, ux, uy, -ux, difference, sum, -difference, -sum};
    const bool wet = rho > 0.f;
#pragma GCC unroll 9
    for (int i = 0; i < kQ; ++i) {
        const float e = 3.f * eu[i];
        const float eq = kWeight[i] * (rho + rho0_psi * (e + 0.5f * e * e - u2));
        f[i] = pick(wet, (1.f - omega) * f[i] + omega * eq, f[i]);
    }
}

/// Eq. 9: the link's κ the mean of its two sites', clamped.
[[gnu::always_inline]] inline float pull(float kappa_here, float kappa_there, float back, float from)
{
    const float kbar = std::min(std::max(0.5f * (kappa_here + kappa_there), 0.f), 1.f);
    return kbar * back + (1.f - kbar) * from;
}

/// The macroscopic update of a streamed site: f evaporated in place; ρ, u out.
[[gnu::always_inline]] inline void update(float* f, int dry_axial, int dry_diagonal, float relief,
                                          const AnchorParams& p, float& rho_out, float& ux_out, float& uy_out)
{
    float rho, mx, my;
    moments(f, rho, mx, my);
    float ux = mx / p.rho0, uy = my / p.rho0;
    const float exposed = float(4 * dry_axial + dry_diagonal) * 0.05f;
    const float rate = p.epsilon_s * (1.f + p.epsilon_relief * (2.f * relief - 1.f)) + p.epsilon_b * exposed;
    const bool evaporates = (rho > 0.f) & (rate > 0.f);
    const float after = std::max(rho - rate, 0.f);
    const float keep = after / rho;
#pragma GCC unroll 9
    for (int i = 0; i < kQ; ++i)
        f[i] = pick(evaporates, f[i] * keep, f[i]);
    rho = pick(evaporates, after, rho);
    const bool stopped = evaporates & (after == 0.f);
    ux = pick(stopped, 0.f, ux);
    uy = pick(stopped, 0.f, uy);
    clamp_speed(ux, uy, p.speed_limit);
    rho_out = rho;
    ux_out = p.speed_scale * ux;
    uy_out = p.speed_scale * uy;
}

/// Streaming and the update of site (x, y) anywhere (the canvas edge a wall), reading the
/// collided lattice through `collided(i, x, y)`.
template <typename Collided>
[[gnu::always_inline]] inline void site_anywhere(const AnchorState& in, AnchorState& out, const AnchorParams& p, int x,
                                                 int y, Collided&& collided)
{
    const int w = in.width(), h = in.height();
    float f[kQ];
    int dry_axial = 0, dry_diagonal = 0;
#pragma GCC unroll 9
    for (int i = 0; i < kQ; ++i) {
        const int sx = x - kEx[i], sy = y - kEy[i];
        const bool inside = sx >= 0 && sx < w && sy >= 0 && sy < h;
        const float back = collided(kOpposite[i], x, y); // (the rest population: its own, no link)
        f[i] = i > 0 && inside ? pull(in.kappa.at(x, y), in.kappa.at(sx, sy), back, collided(i, sx, sy)) : back;
        const int nx = x + kEx[i], ny = y + kEy[i];
        if (i > 0 && nx >= 0 && nx < w && ny >= 0 && ny < h)
            (i <= 4 ? dry_axial : dry_diagonal) += !(in.rho.at(nx, ny) > 0.f);
    }
    update(f, dry_axial, dry_diagonal, in.relief.at(x, y), p, out.rho.at(x, y), out.ux.at(x, y), out.uy.at(x, y));
#pragma GCC unroll 9
    for (int i = 0; i < kQ; ++i)
        out.population(i, x, y) = f[i];
}

/// The ring of collided rows a band streams from: lattice row y in slot y mod 3, its
/// nine populations one row stride apart.
struct Ring {
    std::vector<float> data;
    size_t stride = 0;
    explicit Ring(size_t row_stride) : data(3 * kQ * row_stride, 0.f), stride(row_stride) {}
    float* slot(int y) { return data.data() + size_t((y % 3 + 3) % 3) * kQ * stride; }
    float collided(int i, int x, int y) { return slot(y)[size_t(i) * stride + size_t(x)]; }
};

/// Row y collided into the ring. S: the row stride when known at compile time (0: the
/// planes').
template <size_t S>
INKPLAY_VECTOR_CLONES void collide_row(const AnchorState& in, const AnchorParams& p, int y, Ring& ring)
{
    const int w = in.width();
    const size_t st = S ? S : in.f.stride();
    const float* src = in.f.row(9 * y);
    float* dst = ring.slot(y);
#pragma GCC ivdep
    for (int x = 0; x < w; ++x) {
        float f[kQ];
#pragma GCC unroll 9
        for (int i = 0; i < kQ; ++i)
            f[i] = src[size_t(i) * st + size_t(x)];
        collide(f, p);
#pragma GCC unroll 9
        for (int i = 0; i < kQ; ++i)
            dst[size_t(i) * st + size_t(x)] = f[i];
    }
}

/// Streaming and the update of row y, both neighbour rows inside: its inner sites in
/// one loop, its two end sites the general way.
template <size_t S>
INKPLAY_VECTOR_CLONES void stream_row(const AnchorState& in, AnchorState& out, const AnchorParams& p, int y, Ring& ring)
{
    const int w = in.width();
    const size_t st = S ? S : in.f.stride();
    auto collided = [&](int i, int x, int yy) { return ring.collided(i, x, yy); };
    site_anywhere(in, out, p, 0, y, collided);
    if (w > 1)
        site_anywhere(in, out, p, w - 1, y, collided);
    // Three slots, each population at a constant offset from its slot; the paper's and
    // the water's rows one stride from row y's.
    const float* slot_of[3] = {ring.slot(y - 1), ring.slot(y), ring.slot(y + 1)}; // rows y - 1, y, y + 1
    const float* kappa = in.kappa.row(y);
    const float* relief = in.relief.row(y);
    const float* at = in.rho.row(y);
    float* f_out = out.f.row(9 * y);
    float *rho = out.rho.row(y), *ux = out.ux.row(y), *uy = out.uy.row(y);
    const std::ptrdiff_t row = std::ptrdiff_t(S ? S : in.kappa.stride());
#pragma GCC ivdep
    for (int x = 1; x < w - 1; ++x) {
        float f[kQ];
        f[0] = slot_of[1][x]; // (the rest: its own, no link)
#pragma GCC unroll 9
        for (int i = 1; i < kQ; ++i) {
            // f_i comes from x - e_i: the slot of row y - ey_i, shifted by ex_i
            const float from = slot_of[1 - kEy[i]][size_t(i) * st + size_t(x - kEx[i])];
            const float back = slot_of[1][size_t(kOpposite[i]) * st + size_t(x)];
            f[i] = pull(kappa[x], kappa[std::ptrdiff_t(x - kEx[i]) - kEy[i] * row], back, from);
        }
        const float *up = at - row, *down = at + row;
        const int dry_axial =
            int(!(up[x] > 0.f)) + int(!(at[x + 1] > 0.f)) + int(!(down[x] > 0.f)) + int(!(at[x - 1] > 0.f));
        const int dry_diagonal =
            int(!(up[x + 1] > 0.f)) + int(!(down[x + 1] > 0.f)) + int(!(down[x - 1] > 0.f)) + int(!(up[x - 1] > 0.f));
        update(f, dry_axial, dry_diagonal, relief[x], p, rho[x], ux[x], uy[x]);
#pragma GCC unroll 9
        for (int i = 0; i < kQ; ++i)
            f_out[size_t(i) * st + size_t(x)] = f[i];
    }
}

template <size_t S> void fused_band(const AnchorState& in, AnchorState& out, const AnchorParams& p, int y0, int y1)
{
    const int w = in.width(), h = in.height();
    thread_local Ring ring(0); // (one ring a thread, kept between steps)
    if (ring.stride != in.f.stride())
        ring = Ring(in.f.stride());
    // The band collides the rows it streams from itself, the one above and the one below
    // its own included (its neighbours collide them too: the same values).
    for (int y = std::max(0, y0 - 1); y <= std::min(h - 1, y0); ++y)
        collide_row<S>(in, p, y, ring);
    for (int y = y0; y < y1; ++y) {
        if (y + 1 < h)
            collide_row<S>(in, p, y + 1, ring);
        if (y >= 1 && y + 1 < h) {
            stream_row<S>(in, out, p, y, ring);
        } else {
            auto collided = [&](int i, int x, int yy) { return ring.collided(i, x, yy); };
            for (int x = 0; x < w; ++x)
                site_anywhere(in, out, p, x, y, collided);
        }
    }
}

} // namespace

void plain_step(const AnchorState& in, AnchorState& out, const AnchorParams& p)
{
    const int w = in.width(), h = in.height();
    AnchorState collided;
    collided.f = in.f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float f[kQ];
            for (int i = 0; i < kQ; ++i)
                f[i] = collided.population(i, x, y);
            collide(f, p);
            for (int i = 0; i < kQ; ++i)
                collided.population(i, x, y) = f[i];
        }
    const AnchorState& c = collided;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            site_anywhere(in, out, p, x, y, [&](int i, int sx, int sy) { return c.population(i, sx, sy); });
}

void fused_step(const AnchorState& in, AnchorState& out, const AnchorParams& p, int band)
{
    const int h = in.height();
    const int bands = (h + band - 1) / band;
    constexpr size_t k4K = 3840;
    const bool uhd = in.f.stride() == k4K && in.kappa.stride() == k4K && in.rho.stride() == k4K;
    tbb::parallel_for(0, bands, [&](int b) {
        const int y0 = b * band, y1 = std::min(h, y0 + band);
        if (uhd)
            fused_band<k4K>(in, out, p, y0, y1);
        else
            fused_band<0>(in, out, p, y0, y1);
    });
}

std::string anchor_self_check(const AnchorState& start, const AnchorParams& p, int steps)
{
    AnchorState plain = start, plain_next = start;
    for (int s = 0; s < steps; ++s) {
        plain_step(plain, plain_next, p);
        std::swap(plain.f, plain_next.f), std::swap(plain.rho, plain_next.rho);
        std::swap(plain.ux, plain_next.ux), std::swap(plain.uy, plain_next.uy);
    }
    for (int band : {1, 7, 16, 64}) {
        AnchorState fused = start, fused_next = start;
        for (int s = 0; s < steps; ++s) {
            fused_step(fused, fused_next, p, band);
            std::swap(fused.f, fused_next.f), std::swap(fused.rho, fused_next.rho);
            std::swap(fused.ux, fused_next.ux), std::swap(fused.uy, fused_next.uy);
        }
        auto same = [](const image::Plane& a, const image::Plane& b) {
            for (int y = 0; y < a.height(); ++y)
                for (int x = 0; x < a.width(); ++x)
                    if (std::bit_cast<std::uint32_t>(a.at(x, y)) != std::bit_cast<std::uint32_t>(b.at(x, y)))
                        return false;
            return true;
        };
        if (!same(plain.f, fused.f))
            return "the populations differ at bands of " + std::to_string(band);
        if (!same(plain.rho, fused.rho) || !same(plain.ux, fused.ux) || !same(plain.uy, fused.uy))
            return "rho or u differs at bands of " + std::to_string(band);
    }
    return {};
}

} // namespace inkplay::bench
