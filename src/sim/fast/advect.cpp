#include "sim/fast/kernels.h"
#include "sim/math.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace inkplay::sim::fast {

namespace {

constexpr int kBlock = 128;

/// sim::advect's back trace (eq. 15) for a block of sites, branch-free so that it
/// vectorises (gathers on AVX2/AVX-512): every corner computed, a dry corner
/// contributing an exact +0 where the plain trace skips it, which leaves every sum
/// (non-negative weights, never -0) with the same bits.
struct Traces {
    std::int32_t offset[4][kBlock];  ///< corner offsets into any plane, clamped inside
    float weight[4][kBlock];         ///< bilinear weight, 0 for a dry corner
    float total[kBlock];
    float hinder[kBlock];
    int usable[kBlock];
    int mode[kBlock];  ///< 0 dry: keep; 1 newly wet: eq. 14; 2 traced
};

enum : int { kKeep = 0, kNewlyWet = 1, kTraced = 2 };

[[gnu::always_inline]] inline void trace_block(const State& st, const InkParams& p, int y, int x0, int n,
                                               Traces& t)
{
    const int width = st.width(), height = st.height();
    const std::int32_t stride = std::int32_t(st.rho.stride());
    const float* rho_base = st.rho.row(0);
    const float* rho = st.rho.row(y) + x0;
    const float* rho_prev = st.rho_prev.row(y) + x0;
    const float* ux = st.ux.row(y) + x0;
    const float* uy = st.uy.row(y) + x0;
    const float back = p.pf_back_distribution, gamma = p.gamma, varsigma = p.varsigma;
#pragma GCC ivdep
    for (int j = 0; j < n; ++j) {
        const float bx = float(x0 + j) - back * ux[j];
        const float by = float(y) - back * uy[j];
        const float speed = std::sqrt(ux[j] * ux[j] + uy[j] * uy[j]);
        // smoothstep(0, varsigma, speed); varsigma <= 0 is a step
        const float s = clampf((speed - 0.f) / (varsigma - 0.f), 0.f, 1.f);
        const float ramp = varsigma <= 0.f ? (speed < 0.f ? 0.f : 1.f) : s * s * (3.f - 2.f * s);
        t.hinder[j] = lerpf(1.f, gamma, ramp);
        const int cx0 = (int)std::floor(bx), cy0 = (int)std::floor(by);
        const float tx = bx - float(cx0), ty = by - float(cy0);
        float total = 0.f;
        bool near_dry = false;
        for (int k = 0; k < 4; ++k) {
            const int gx = cx0 + (k & 1), gy = cy0 + (k >> 1);
            const bool inside = gx >= 0 && gy >= 0 && gx < width && gy < height;
            const int sx = std::min(std::max(gx, 0), width - 1), sy = std::min(std::max(gy, 0), height - 1);
            const std::int32_t at = sy * stride + sx;
            const float corner_rho = rho_base[at];  // (at is clamped: always a real site)
            const bool wet = inside && corner_rho > 0.f;
            const float wx = (k & 1) ? tx : 1.f - tx;
            const float wy = (k >> 1) ? ty : 1.f - ty;
            const float w = select(wet, wx * wy, 0.f);
            near_dry |= !wet && std::fabs(bx - float(gx)) < 0.5f && std::fabs(by - float(gy)) < 0.5f;
            t.offset[k][j] = at;
            t.weight[k][j] = w;
            total += w;
        }
        t.total[j] = total;
        t.usable[j] = !near_dry && total > 0.f;
        t.mode[j] = !(rho[j] > 0.f) ? kKeep : !(rho_prev[j] > 0.f) ? kNewlyWet : kTraced;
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
    const int width = st.width(), height = st.height();
    Traces t;
    for (int y = tile.y0; y < tile.y1; ++y) {
        for (int b0 = tile.x0; b0 < tile.x1; b0 += kBlock) {
            const int n = std::min(kBlock, tile.x1 - b0);
            trace_block(st, p, y, b0, n, t);
            for (int c = 0; c < nc; ++c) {
                const float* pf = st.pf[c].row(0);
                const float* own_row = st.pf[c].row(y) + b0;
                float* out = scratch.pf[c].row(y) + b0;
#pragma GCC ivdep
                for (int j = 0; j < n; ++j) {
                    const float own = own_row[j];
                    float sum = 0.f;
                    for (int k = 0; k < 4; ++k)
                        sum += select(t.weight[k][j] > 0.f, t.weight[k][j] * pf[t.offset[k][j]], 0.f);
                    const float traced = select(t.usable[j] != 0, sum / t.total[j], own);
                    out[j] = select(t.mode[j] == kTraced, lerpf(traced, own, t.hinder[j]), own);
                }
            }
            for (int j = 0; j < n; ++j) {  // eq. 14 for the few sites wet for the first time
                if (t.mode[j] != kNewlyWet)
                    continue;
                const int x = b0 + j;
                const float rho = st.rho.row(y)[x];
                for (int c = 0; c < nc; ++c) {
                    float sum = 0.f;  // the pigment of the water that streamed in (f_0 brought none)
                    for (int i = 1; i < d2q9::q; ++i) {
                        const int sx = x - d2q9::ex[i], sy = y - d2q9::ey[i];
                        if (sx >= 0 && sy >= 0 && sx < width && sy < height)
                            sum += st.f[i].row(y)[x] * st.pf[c].row(sy)[sx];
                    }
                    scratch.pf[c].row(y)[x] = clampf(sum / rho, 0.f, 1.f);
                }
            }
        }
    }
}

}  // namespace inkplay::sim::fast
