#include "sim/math.h"
#include "sim/phases.h"

#include <cmath>

namespace inkplay::sim {

namespace {

/// Eq. 15's sample point, with correct bilinear weights (the thesis' lerp order swaps
/// the vertical weight), each corner's weight times its water: the concentration of
/// the water found there, so that a nearly empty corner, whose concentration may be
/// high (its water evaporated and left its pigment), brings only the little pigment
/// it holds. `usable` is false when the point lies within half a cell of a dry site:
/// then the site keeps its own pigment so none leaks in from outside the wet area.
/// Dry corners further away are left out and the weights renormalised.
struct BackTrace {
    bool usable = false;
    int count = 0;
    int x[4], y[4];
    float weight[4];
    float total = 0;
};

BackTrace back_trace(const State& st, float bx, float by)
{
    BackTrace t;
    const int x0 = (int)std::floor(bx), y0 = (int)std::floor(by);
    const float tx = bx - float(x0), ty = by - float(y0);
    for (int j = 0; j < 4; ++j) {
        const int gx = x0 + (j & 1), gy = y0 + (j >> 1);  // corner on the unwrapped grid
        int cx, cy;
        const bool inside = neighbour(st, gx, gy, 0, 0, cx, cy);
        const float wx = (j & 1) ? tx : 1.f - tx;
        const float wy = (j >> 1) ? ty : 1.f - ty;
        const float water = inside ? st.rho.row(cy)[cx] : 0.f;
        const bool wet = water > 0.f;
        if (!wet) {
            if (std::fabs(bx - float(gx)) < 0.5f && std::fabs(by - float(gy)) < 0.5f)
                return t;
            continue;
        }
        t.x[t.count] = cx;
        t.y[t.count] = cy;
        t.weight[t.count] = wx * wy * water;
        t.total += wx * wy * water;
        ++t.count;
    }
    t.usable = t.total > 0.f;
    return t;
}

float sample(const Plane& pf, const BackTrace& t)
{
    float sum = 0.f;
    for (int j = 0; j < t.count; ++j)
        sum += t.weight[j] * pf.row(t.y[j])[t.x[j]];
    return sum / t.total;
}

}  // namespace

void advect(const State& st, const InkParams& p, Scratch& scratch, Tile tile)
{
    const int nc = st.channels.count();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho = st.rho.row(y);
        const float* rho_prev = st.rho_prev.row(y);
        const float* ux = st.ux.row(y);
        const float* uy = st.uy.row(y);
        for (int x = tile.x0; x < tile.x1; ++x) {
            if (!(rho[x] > 0.f)) {
                for (int c = 0; c < nc; ++c)
                    scratch.pf[c].row(y)[x] = st.pf[c].row(y)[x];
                continue;
            }
            if (!(rho_prev[x] > 0.f)) {
                // Eq. 14: a site that became wet this step takes the pigment of the
                // water that streamed in, weighted by its distributions. f_0 brought
                // nothing, which lightens the new front (the light fringe).
                for (int c = 0; c < nc; ++c) {
                    float sum = 0.f;
                    for (int i = 1; i < d2q9::q; ++i) {
                        int sx, sy;
                        if (neighbour(st, x, y, -d2q9::ex[i], -d2q9::ey[i], sx, sy))
                            sum += st.f[i].row(y)[x] * st.pf[c].row(sy)[sx];
                    }
                    scratch.pf[c].row(y)[x] = std::max(sum / rho[x], 0.f);
                }
                continue;
            }
            // Eq. 15, the thesis' pfBackDistribution stretching the trace.
            const float bx = float(x) - p.pf_back_distribution * ux[x];
            const float by = float(y) - p.pf_back_distribution * uy[x];
            // MoXi's hindrance: in slow flow the pigment lags behind the water. The
            // water the site gained this step (counted before this step's evaporation,
            // which the fixture accounts for) brings only what followed it, the traced
            // pigment less what lagged: a site fed as fast as it evaporates gathers the
            // pigment its water brings (the dark rim), not a concentration that grows
            // by itself.
            const float speed = std::sqrt(ux[x] * ux[x] + uy[x] * uy[x]);
            const float gamma = at_site(site_row(p.gamma_at, y), p.gamma, x);  // (art direction)
            const float varsigma = at_site(site_row(p.varsigma_at, y), p.varsigma, x);
            const float hinder = lerpf(1.f, gamma, smoothstep(0.f, varsigma, speed));
            const float water = rho[x] + st.evaporated.row(y)[x];
            const float kept = std::min(water, rho_prev[x]) / water, gained = std::max(water - rho_prev[x], 0.f) / water;
            const BackTrace trace = back_trace(st, bx, by);
            for (int c = 0; c < nc; ++c) {
                const float own = st.pf[c].row(y)[x];
                const float traced = trace.usable ? sample(st.pf[c], trace) : own;
                scratch.pf[c].row(y)[x] = lerpf(traced, own, hinder) * kept + traced * (1.f - hinder) * gained;
            }
        }
    }
}

}  // namespace inkplay::sim
