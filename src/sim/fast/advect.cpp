#include "sim/fast/kernels.h"
#include "sim/math.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace inkplay::sim::fast {

namespace {

/// sim::advect's back trace on a closed canvas, as offsets into the planes (every
/// float plane of one size has one stride), so each channel's sample is four loads.
struct Trace {
    bool usable = false;
    int count = 0;
    std::ptrdiff_t offset[4];
    float weight[4];
    float total = 0;
};

inline Trace back_trace(const float* rho, std::ptrdiff_t stride, int width, int height, float bx, float by)
{
    Trace t;
    const int x0 = (int)std::floor(bx), y0 = (int)std::floor(by);
    const float tx = bx - float(x0), ty = by - float(y0);
    for (int j = 0; j < 4; ++j) {
        const int gx = x0 + (j & 1), gy = y0 + (j >> 1);
        const bool inside = gx >= 0 && gy >= 0 && gx < width && gy < height;
        const float wx = (j & 1) ? tx : 1.f - tx;
        const float wy = (j >> 1) ? ty : 1.f - ty;
        const std::ptrdiff_t at = std::ptrdiff_t(gy) * stride + gx;
        if (!(inside && rho[at] > 0.f)) {  // dry: within half a cell, the site keeps its own pigment
            if (std::fabs(bx - float(gx)) < 0.5f && std::fabs(by - float(gy)) < 0.5f)
                return t;
            continue;
        }
        t.offset[t.count] = at;
        t.weight[t.count] = wx * wy;
        t.total += wx * wy;
        ++t.count;
    }
    t.usable = t.total > 0.f;
    return t;
}

inline float sample(const float* plane, const Trace& t)
{
    float sum = 0.f;
    for (int j = 0; j < t.count; ++j)
        sum += t.weight[j] * plane[t.offset[j]];
    return sum / t.total;
}

}  // namespace

void advect(const State& st, const InkParams& p, Scratch& scratch, Tile tile)
{
    if (st.periodic) {  // wrapping corners: the plain phase (tests and tileable paper only)
        sim::advect(st, p, scratch, tile);
        return;
    }
    const int nc = st.channels.count();
    const int width = st.width(), height = st.height();
    const std::ptrdiff_t stride = std::ptrdiff_t(st.rho.stride());
    const float* rho_base = st.rho.row(0);
    std::vector<const float*> pf_base(nc);
    std::vector<float*> out_base(nc);
    for (int c = 0; c < nc; ++c) {
        pf_base[c] = st.pf[c].row(0);
        out_base[c] = scratch.pf[c].row(0);
    }
    const float back = p.pf_back_distribution, gamma = p.gamma, varsigma = p.varsigma;
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho = st.rho.row(y);
        const float* rho_prev = st.rho_prev.row(y);
        const float* ux = st.ux.row(y);
        const float* uy = st.uy.row(y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            const std::ptrdiff_t here = std::ptrdiff_t(y) * stride + x;
            if (!(rho[x] > 0.f)) {
                for (int c = 0; c < nc; ++c)
                    out_base[c][here] = pf_base[c][here];
                continue;
            }
            if (!(rho_prev[x] > 0.f)) {
                // Eq. 14: the pigment of the water that streamed in (f_0 brought none).
                for (int c = 0; c < nc; ++c) {
                    float sum = 0.f;
                    for (int i = 1; i < d2q9::q; ++i) {
                        const int sx = x - d2q9::ex[i], sy = y - d2q9::ey[i];
                        if (sx >= 0 && sy >= 0 && sx < width && sy < height)
                            sum += st.f[i].row(y)[x] * pf_base[c][std::ptrdiff_t(sy) * stride + sx];
                    }
                    out_base[c][here] = clampf(sum / rho[x], 0.f, 1.f);
                }
                continue;
            }
            // Eq. 15 with pfBackDistribution, and MoXi's hindrance.
            const float bx = float(x) - back * ux[x];
            const float by = float(y) - back * uy[x];
            const float speed = std::sqrt(ux[x] * ux[x] + uy[x] * uy[x]);
            const float hinder = lerpf(1.f, gamma, smoothstep(0.f, varsigma, speed));
            const Trace trace = back_trace(rho_base, stride, width, height, bx, by);
            for (int c = 0; c < nc; ++c) {
                const float own = pf_base[c][here];
                const float traced = trace.usable ? sample(pf_base[c], trace) : own;
                out_base[c][here] = lerpf(traced, own, hinder);
            }
        }
    }
}

}  // namespace inkplay::sim::fast
