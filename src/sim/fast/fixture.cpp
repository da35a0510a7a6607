#include "sim/fast/kernels.h"
#include "sim/math.h"

#include <algorithm>

namespace inkplay::sim::fast {

INKPLAY_VECTOR_CLONES
void fixture_row(State& st, const InkParams& p, int y, int x0, int x1, const float* const* flow_in,
                 float* const* flow_out)
{
    const int nc = st.channels.count();
    const int glue = st.channels.glue(), alpha = st.channels.alpha();
    const float mu = p.mu, xi = p.xi, eta = p.eta;
    constexpr int kBlock = 256;
    float rate[kBlock], fixed[kBlock];
    int active[kBlock];  // 0 or 1: an int array vectorises where bool does not
    const float* rho = st.rho.row(y);
    const float* rho_prev = st.rho_prev.row(y);
    const float* g = flow_in[glue];
    float* h = st.h.row(y);
    float* trim = st.rho_trim.row(y);
    for (int b0 = x0; b0 < x1; b0 += kBlock) {
        const int n = std::min(kBlock, x1 - b0);
#pragma GCC ivdep
        for (int j = 0; j < n; ++j) {  // fixture_rate(), as selects
            const int x = b0 + j;
            const float r = rho[x], before = rho_prev[x];
            const float loss = std::max(before - r, 0.f);
            float F = before > 0.f ? loss / before : 0.f;
            const float mu_star = clampf(mu + xi * g[x], 0.f, 1.f);
            const float t = clampf((r - 0.f) / (mu_star - 0.f), 0.f, 1.f);
            const float shallow = mu_star <= 0.f ? (r < 0.f ? 0.f : 1.f) : t * t * (3.f - 2.f * t);
            F = std::max(F * (1.f - shallow), eta);
            F = r > 0.f ? F : 1.f;
            rate[j] = std::min(F, 1.f);
            active[j] = (before > 0.f) | (r > 0.f);  // else never wet this step: nothing moves
            fixed[j] = 0.f;
        }
        for (int c = 0; c < nc; ++c) {
            const float* pf_in = flow_in[c] + b0;
            float* pf_out = flow_out[c] + b0;
            float* px = st.px[c].row(y) + b0;
            const bool counts = c != alpha;  // h counts matter (pigment, glue), not coverage
#pragma GCC ivdep
            for (int j = 0; j < n; ++j) {
                const float flow = pf_in[j], fixed_before = px[j];
                const float moved = rate[j] * flow;
                const bool on = active[j] != 0;
                px[j] = select(on, fixed_before + moved, fixed_before);
                pf_out[j] = select(on, flow - moved, flow);
                fixed[j] = select(counts, fixed[j] + moved, fixed[j]);
            }
        }
#pragma GCC ivdep
        for (int j = 0; j < n; ++j) {
            const int x = b0 + j;
            const bool on = active[j] != 0;
            const float kept = trim[x], r = rho[x];
            h[x] = select(on, h[x] + fixed[j], h[x]);
            trim[x] = select(on, kept < r ? r : kept, kept);  // std::max(kept, r)
        }
    }
}

void fixture(State& st, std::vector<Plane>& flow, const InkParams& p, Tile tile)
{
    std::vector<float*> rows(flow.size());
    for (int y = tile.y0; y < tile.y1; ++y) {
        for (size_t c = 0; c < flow.size(); ++c)
            rows[c] = flow[c].row(y);
        fixture_row(st, p, y, tile.x0, tile.x1, rows.data(), rows.data());
    }
}

}  // namespace inkplay::sim::fast
