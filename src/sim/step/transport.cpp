#include "sim/step/transport.h"

#include "sim/math.h"
#include "sim/pigment/palette_fit.h"
#include "sim/pigment/pigment_exchange.h"
#include "image/vector_clones.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace inkplay::sim {

void TransportScratch::need(int width, int height)
{
    if (share.empty()) {
        for (Plane& f : flux)
            f.reset(width, height);
        share.reset(width, height);
    }
}

namespace {

/// A site's eight links, in one fixed order (the order of every sum below): k < 4
/// the owned links, to x - e_d; k >= 4 the links the neighbours x + e_d own.
constexpr int kLinks = 8;
constexpr int partner_dx(int k) { return k < 4 ? -d2q9::ex[kLinkDirections[k]] : d2q9::ex[kLinkDirections[k - 4]]; }
constexpr int partner_dy(int k) { return k < 4 ? -d2q9::ey[kLinkDirections[k]] : d2q9::ey[kLinkDirections[k - 4]]; }

/// Leaves a hair of every site's pigment behind, so that rounding in the sums of
/// what leaves never takes an amount below zero.
constexpr float kMostSent = 0.9999f;

/// Diffusion's weight of link k, as a share of the diffusivity D: axial links 2/3,
/// diagonal 1/6 (the isotropic nine-point Laplacian: a = 4 b, D = a + 2 b), so the
/// lattice's directions do not show in what spreads.
constexpr float diffusion_weight(int k)
{
    const int d = kLinkDirections[k & 3];
    return (d2q9::ex[d] != 0 && d2q9::ey[d] != 0) ? 1.f / 6.f : 2.f / 3.f;
}
/// The most a site can lose to diffusion in a step, as a share of its pigment:
/// every link's weight, D = 1 (4 x 2/3 + 4 x 1/6).
constexpr float kDiffusionOut = 10.f / 3.f;

/// The pigment that crosses link k into the site is carried by `in`, the net water
/// into it, times the donor's share and the donor's concentration, and diffused,
/// `mixing` (the link's coefficient x the water on its drier side) times the
/// difference in concentration:
///     carried = (in > 0 ? w c_there : w c_here) + mixing (c_there - c_here),
/// w = in x the donor's share (weighed()). It is linear in the two concentrations,
///     carried = there_k c_there + here_k c_here,
///     there_k = (in > 0 ? w : 0) + mixing,   here_k = (in > 0 ? 0 : w) - mixing,
/// and the weights are the same for every constituent: they are worked out once a
/// site (link_weights()), and each constituent's amount is then
///     c_here (water + sum_k here_k) + sum_k there_k c_there_k
/// (one multiply-add a link). At the partner the same link has the weights with the
/// sign turned (w and mixing change sign with `in`), so what one site loses the other
/// gains, to the rounding of the sums.
struct LinkWeights {
    float there, here;
};
[[gnu::always_inline]] inline LinkWeights link_weights(float in, float weighed, float mixing)
{
    return {(in > 0.f ? weighed : 0.f) + mixing, (in > 0.f ? 0.f : weighed) - mixing};
}

/// The water a link carries into the site times the donor's share.
[[gnu::always_inline]] inline float weighed(float in, float share_there, float share_here)
{
    return in > 0.f ? in * share_there : in * share_here;
}

/// A link's `mixing` (link_weights()): diffusion acts between wet sites only, in the
/// water the drier of them holds.
[[gnu::always_inline]] inline float mixing(float coefficient, float water_here, float water_there)
{
    return coefficient * std::max(std::min(water_here, water_there), 0.f);
}

/// The net water into site (x, y) across link k; where the partner is, if it is inside.
struct Partner {
    bool inside;
    int x, y;
};

inline Partner partner(const State& st, int x, int y, int k)
{
    Partner q;
    q.inside = neighbour(st, x, y, partner_dx(k), partner_dy(k), q.x, q.y);
    return q;
}

inline float net_in(const LinkFlux& flux, int x, int y, int k, const Partner& q)
{
    if (k < 4)
        return flux[k].row(y)[x];  // (streaming wrote 0 across a wall)
    return q.inside ? -flux[k - 4].row(q.y)[q.x] : 0.f;
}

/// Row pointers of a plane around row y, indexed by x: the partner of link k at x is
/// at(k)[x] (interior sites only).
struct Around {
    const float* rows[3];
    Around(const Plane& p, int y) : rows{p.row(y - 1), p.row(y), p.row(y + 1)} {}
    [[gnu::always_inline]] const float* at(int k) const { return rows[1 + partner_dy(k)] + partner_dx(k); }
};

/// The net water into each interior site of a row across link k, indexed by x.
struct Inflow {
    const float* own[4];
    const float* theirs[4];
    Inflow(const LinkFlux& flux, int y)
    {
        for (int j = 0; j < 4; ++j) {
            own[j] = flux[j].row(y);
            const int d = kLinkDirections[j];
            theirs[j] = flux[j].row(y + d2q9::ey[d]) + d2q9::ex[d];
        }
    }
    [[gnu::always_inline]] float at(int k, int x) const { return k < 4 ? own[k][x] : -theirs[k - 4][x]; }
};

/// The interior columns [ix0, ix1) of a tile's row y: every partner inside the canvas
/// without wrapping. Empty on the first and last rows.
void interior(const State& st, const Tile& tile, int y, int& ix0, int& ix1)
{
    const bool row = y >= 1 && y < st.height() - 1;
    ix0 = row ? std::max(tile.x0, 1) : tile.x1;
    ix1 = row ? std::max(ix0, std::min(tile.x1, st.width() - 1)) : tile.x1;
}

/// MoXi's hindrance (1 - gamma*: pigment lags in slow water) limited to what the site
/// holds, `out` the water that leaves it.
[[gnu::always_inline]] inline float share_of(float rho_prev, float out, float ux, float uy, float gamma,
                                             float varsigma, float diffusion)
{
    const float speed = std::sqrt(ux * ux + uy * uy);
    float share = 1.f - lerpf(1.f, gamma, smoothstep(0.f, varsigma, speed));
    // (what diffusion may take leaves less for the flow to send)
    const float most = rho_prev * (kMostSent - kDiffusionOut * diffusion);
    share = share * out > most ? most / out : share;
    return rho_prev > 0.f ? share : 0.f;
}

/// A parameter's row over a tile: art direction's values per site or, where it gives
/// none, the shot's value at every site, so that a loop reads a row either way. (A
/// choice between a row and the shot's value a site compiles to AVX-512 loads masked
/// off a null row: each faults and is suppressed, a microcode assist a site, measured
/// at half of the share's time.)
class ParamRow {
public:
    ParamRow(const Plane* at, float value, const Tile& tile) : m_at(at), m_x0(tile.x0)
    {
        if (!at)
            m_shot.assign(size_t(tile.x1 - tile.x0), value);
    }
    const float* row(int y) const { return m_at ? m_at->row(y) : m_shot.data() - m_x0; }

private:
    const Plane* m_at;
    int m_x0;
    std::vector<float> m_shot;
};

template <typename Edge, typename Middle>
[[gnu::always_inline]] inline void each_site(const State& st, const Tile& tile, int y, Edge&& edge, Middle&& middle)
{
    int ix0, ix1;
    interior(st, tile, y, ix0, ix1);
    for (int x = tile.x0; x < ix0; ++x)
        edge(x);
    middle(ix0, ix1);
    for (int x = std::max(ix0, ix1); x < tile.x1; ++x)
        edge(x);
}

}  // namespace

INKPLAY_VECTOR_CLONES
void pigment_share(const State& st, const InkParams& p, TransportScratch& t, Tile tile)
{
    const ParamRow gamma_rows(p.gamma_at, p.gamma, tile), varsigma_rows(p.varsigma_at, p.varsigma, tile);
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho_prev = st.rho_prev.row(y);
        const float* ux = st.ux.row(y);
        const float* uy = st.uy.row(y);
        const float* gamma = gamma_rows.row(y);
        const float* varsigma = varsigma_rows.row(y);
        float* share = t.share.row(y);
        auto edge = [&](int x) {
            float out = 0.f;
            for (int k = 0; k < kLinks; ++k)
                out += std::max(-net_in(t.flux, x, y, k, partner(st, x, y, k)), 0.f);
            share[x] = share_of(rho_prev[x], out, ux[x], uy[x], gamma[x], varsigma[x], p.pigment_diffusion);
        };
        auto middle = [&](int x0, int x1) {
            if (x0 >= x1)
                return;
            const Inflow in(t.flux, y);
#pragma GCC ivdep
            for (int x = x0; x < x1; ++x) {
                float out = 0.f;
#pragma GCC unroll 8
                for (int k = 0; k < kLinks; ++k)
                    out += std::max(-in.at(k, x), 0.f);
                share[x] = share_of(rho_prev[x], out, ux[x], uy[x], gamma[x], varsigma[x], p.pigment_diffusion);
            }
        };
        each_site(st, tile, y, edge, middle);
    }
}

INKPLAY_VECTOR_CLONES
void transport_and_settle(State& st, const InkParams& p, const TransportScratch& t, std::vector<Plane>& pf_out,
                          Tile tile)
{
    const int nc = st.channels.count();
    const int alpha = st.channels.alpha(), glue = st.channels.glue();
    ExchangeRates rates[Palette::kMaxPigments];
    const int exchanged = exchange_rates(p, rates);
    // (per call, not thread_local: a thread's first use of a thread_local costs a
    // symbol look-up in the dynamic linker, measured at a sixth of the step)
    std::vector<float> amounts;  // nc rows of the tile's width: the amounts after transport
    const int width = tile.x1 - tile.x0;
    float coefficient[kLinks];
    for (int k = 0; k < kLinks; ++k)
        coefficient[k] = diffusion_weight(k) * p.pigment_diffusion;
    amounts.resize(size_t(nc) * size_t(width));
    std::vector<float> rates_row, fixed_row;  // per site: the fixture's rate, the matter it settles
    std::vector<std::uint8_t> touched_row;     // per site: wet this step, or pigment arrived
    rates_row.resize(size_t(width));
    fixed_row.resize(size_t(width));
    touched_row.resize(size_t(width));
    const ParamRow mu_rows(p.mu_at, p.mu, tile), xi_rows(p.xi_at, p.xi, tile), eta_rows(p.eta_at, p.eta, tile);
    // per link and site of a row: the weight of the partner's concentration
    // (link_weights()); per site: the weight of its own, its water plus every link's
    std::vector<float> link_there(size_t(kLinks) * size_t(width));
    std::vector<float> keep_row(static_cast<size_t>(width));
    float* keep = keep_row.data() - tile.x0;
    auto there_row = [&](int k) { return link_there.data() + size_t(k) * size_t(width) - tile.x0; };
    for (int y = tile.y0; y < tile.y1; ++y) {
        const float* rho = st.rho.row(y);
        const float* rho_prev = st.rho_prev.row(y);
        const float* evaporated = st.evaporated.row(y);
        const float* share = t.share.row(y);
        // 1. Transport. What every constituent shares: each link's weights, from the
        // net water in, the donor's share and the diffusion's mixing.
        {
            auto edge = [&](int x) {
                float here = rho_prev[x] > 0.f ? rho_prev[x] : 0.f;
                for (int k = 0; k < kLinks; ++k) {
                    const Partner q = partner(st, x, y, k);
                    const float in = net_in(t.flux, x, y, k, q);
                    const float share_there = q.inside ? t.share.row(q.y)[q.x] : 0.f;
                    const float water_there = q.inside ? st.rho_prev.row(q.y)[q.x] : 0.f;
                    const LinkWeights w = link_weights(in, weighed(in, share_there, share[x]),
                                                       mixing(coefficient[k], rho_prev[x], water_there));
                    there_row(k)[x] = w.there;
                    here += w.here;
                }
                keep[x] = here;
            };
            auto middle = [&](int x0, int x1) {
                if (x0 >= x1)
                    return;
                const Inflow in(t.flux, y);
                const Around shares(t.share, y), water(st.rho_prev, y);
#pragma GCC ivdep
                for (int x = x0; x < x1; ++x)
                    keep[x] = rho_prev[x] > 0.f ? rho_prev[x] : 0.f;
#pragma GCC unroll 8
                for (int k = 0; k < kLinks; ++k) {
                    float* there_k = there_row(k);
                    const float* share_there = shares.at(k);
                    const float* water_there = water.at(k);
#pragma GCC ivdep
                    for (int x = x0; x < x1; ++x) {
                        const float water_in = in.at(k, x);
                        const LinkWeights w = link_weights(water_in, weighed(water_in, share_there[x], share[x]),
                                                           mixing(coefficient[k], rho_prev[x], water_there[x]));
                        there_k[x] = w.there;
                        keep[x] += w.here;
                    }
                }
            };
            each_site(st, tile, y, edge, middle);
        }
        // Then each constituent's amount: what its own concentration keeps, plus what
        // each link brings, link by link in a fixed order.
        for (int c = 0; c < nc; ++c) {
            const float* pf = st.pf[c].row(y);
            float* amount = amounts.data() + size_t(c) * size_t(width) - tile.x0;
            auto edge = [&](int x) {
                float sum = pf[x] * keep[x];
                for (int k = 0; k < kLinks; ++k) {
                    const Partner q = partner(st, x, y, k);
                    const float conc_there = q.inside ? st.pf[c].row(q.y)[q.x] : 0.f;
                    sum += there_row(k)[x] * conc_there;
                }
                amount[x] = sum;
            };
            auto middle = [&](int x0, int x1) {
                if (x0 >= x1)
                    return;
                const Around conc(st.pf[c], y);
                const float* there_k[kLinks];
                for (int k = 0; k < kLinks; ++k)
                    there_k[k] = there_row(k);
#pragma GCC ivdep
                for (int x = x0; x < x1; ++x) {
                    float sum = pf[x] * keep[x];
#pragma GCC unroll 8
                    for (int k = 0; k < kLinks; ++k)
                        sum += there_k[k][x] * conc.at(k)[x];
                    amount[x] = sum;
                }
            };
            each_site(st, tile, y, edge, middle);
        }
        // 2. The fixture on the amounts: each site's rate, then each constituent in a
        // loop of its own (they vectorise), then a palette's exchange.
        float* h = st.h.row(y);
        float* trim = st.rho_trim.row(y);
        const float* mu = mu_rows.row(y);
        const float* xi = xi_rows.row(y);
        const float* eta = eta_rows.row(y);
        const float* grain = st.grain.row(y);
        float* rate = rates_row.data() - tile.x0;
        float* fixed = fixed_row.data() - tile.x0;
        std::uint8_t* touched = touched_row.data() - tile.x0;
        const float* glue_amount = amounts.data() + size_t(glue) * size_t(width) - tile.x0;
        // A site is touched when it was wet this step or pigment arrived...
#pragma GCC ivdep
        for (int x = tile.x0; x < tile.x1; ++x)
            touched[x] = std::uint8_t((rho_prev[x] > 0.f) | (rho[x] > 0.f));
        for (int c = 0; c < nc; ++c) {
            const float* amount = amounts.data() + size_t(c) * size_t(width) - tile.x0;
#pragma GCC ivdep
            for (int x = tile.x0; x < tile.x1; ++x)
                touched[x] |= std::uint8_t(amount[x] != 0.f);
        }
        // ...and settles at its rate: everything where it is dry (fixture_rate gives 1
        // there whatever the rest computed, so every site computes it).
        const float fibre_fixture = p.fibre_fixture, grain_mean = st.grain_mean;
#pragma GCC ivdep
        for (int x = tile.x0; x < tile.x1; ++x) {
            // The water the pigment was carried in: what is here and what went to the air.
            const float water = rho[x] + evaporated[x];
            rate[x] = fixture_rate(rho_prev[x], rho[x], glue_amount[x] / water, evaporated[x], mu[x], xi[x], eta[x],
                                   fibre_settling(fibre_fixture, grain[x], grain_mean));
            fixed[x] = 0.f;
        }
        for (int c = 0; c < nc; ++c) {
            const float* amount = amounts.data() + size_t(c) * size_t(width) - tile.x0;
            const float* pf_in = st.pf[c].row(y);
            float* px = st.px[c].row(y);
            float* out = pf_out[c].row(y);
            const bool matter = c != alpha;  // h counts matter (pigment, glue), not coverage
#pragma GCC ivdep
            for (int x = tile.x0; x < tile.x1; ++x) {
                const float settled = rate[x] * amount[x];  // (0 where nothing is: px stays)
                px[x] += settled;
                const float suspended = rho[x] > 0.f ? (amount[x] - settled) / rho[x] : 0.f;
                out[x] = touched[x] ? suspended : pf_in[x];  // (untouched: as it was)
                fixed[x] += matter ? settled : 0.f;
            }
        }
#pragma GCC ivdep
        for (int x = tile.x0; x < tile.x1; ++x) {
            h[x] += fixed[x];
            // MoXi's boundary trimming remembers how much water reached each site.
            trim[x] = touched[x] ? std::max(trim[x], rho[x]) : trim[x];
        }
        if (exchanged) {
            // A palette's pigments, each in a loop of its own. A site that was not
            // touched comes back exactly as it was (pigment_exchange.h: dry, its rates
            // are 0), so no site is left out; the fold reads `dried` before any update.
            float* dried = st.dried.row(y);
            const float* relief = st.relief.row(y);
            for (int c = 0; c < exchanged; ++c) {
                float* out = pf_out[c].row(y);
                float* px = st.px[c].row(y);
                float* under = st.under[c].row(y);
#pragma GCC ivdep
                for (int x = tile.x0; x < tile.x1; ++x) {
                    const ExchangeSite site = exchange_site(rho[x] > 0.f && dried[x] != 0.f, rho[x], relief[x]);
                    exchange_pigment(site, rates[c], out[x], px[x], under[x], h[x]);
                }
            }
#pragma GCC ivdep
            for (int x = tile.x0; x < tile.x1; ++x)
                dried[x] = dried_after(touched[x] != 0, rho[x], dried[x]);
        }
    }
}

}  // namespace inkplay::sim
