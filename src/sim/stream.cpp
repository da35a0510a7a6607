#include "sim/math.h"
#include "sim/phases.h"

namespace inkplay::sim {

void stream(const State& st, const InkParams& p, Scratch& scratch, WaterLedger& ledger, Rows rows)
{
    const int width = st.width();
    for (int y = rows.y0; y < rows.y1; ++y) {
        const float* kappa = st.kappa.row(y);
        const std::uint8_t* pinned = st.pinned.row(y);
        double lost = 0.0;
        std::copy_n(st.f[0].row(y), width, scratch.f[0].row(y));  // rest particles stay
        for (int i = 1; i < d2q9::q; ++i) {
            const int k = d2q9::opposite[i];
            const float* fk = st.f[k].row(y);
            float* out = scratch.f[i].row(y);
            for (int x = 0; x < width; ++x) {
                int sx, sy;
                const bool inside = neighbour(st, x, y, -d2q9::ex[i], -d2q9::ey[i], sx, sy);
                // Eq. 9: the link's kappa is the mean of its two sites, clamped to
                // [0, 1] so that both weights stay non-negative. The frame's edge is
                // a closed wall (full bounce-back), so no water leaves the canvas.
                float kbar = 1.f, from_neighbour = 0.f;
                bool pinned_link = false;
                if (inside) {
                    kbar = clampf(0.5f * (kappa[x] + st.kappa.row(sy)[sx]), 0.f, 1.f);
                    pinned_link = pinned[x] || st.pinned.row(sy)[sx];
                    from_neighbour = (1.f - kbar) * st.f[i].row(sy)[sx];
                }
                float bounced = kbar * fk[x];
                if (pinned_link && p.epsilon_b > 0.f) {
                    // Boundary evaporation: water bounced by a pinning site loses
                    // epsilon_b (MoXi), which darkens the stain's edge.
                    const float loss = p.epsilon_b * bounced;
                    bounced -= loss;
                    lost += loss;
                }
                out[x] = bounced + from_neighbour;
            }
        }
        ledger.boundary[y] = lost;
    }
}

}  // namespace inkplay::sim
