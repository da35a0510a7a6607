#include "sim/fast/kernels.h"
#include "sim/math.h"
#include "sim/palette_fit.h"
#include "sim/pigment_exchange.h"

#include <algorithm>
#include <utility>

namespace inkplay::sim::fast {

namespace {

/// fixture_rate() for one site, as selects; `active`: the site held water this
/// step (else nothing moves).
[[gnu::always_inline]] inline float site_rate(float r, float before, float glue, float evaporated, float mu, float xi,
                                              float eta, int& active)
{
    const float loss = std::max(before - r, 0.f);
    float F = before > 0.f ? loss / before : 0.f;
    const float mu_star = clampf(mu + xi * glue, 0.f, 1.f);
    const float shallow = smoothstep_from_zero(mu_star, r);
    F = std::max(F * (1.f - shallow), eta);
    F = std::max(F, (evaporated - r) / (r + evaporated));
    F = r > 0.f ? F : 1.f;
    active = (before > 0.f) | (r > 0.f);
    return std::min(F, 1.f);
}

/// What stays suspended per unit of concentration at a site where F settles: the
/// pigment of the water here and of the water that evaporated (`water`, rho plus
/// it), less F of it, in the water left (= sim::fixture; 0 once dry).
[[gnu::always_inline]] inline float suspended_share(float F, float water, float r)
{
    return select(r > 0.f, (1.f - F) * water / r, 0.f);
}

/// One constituent of one site: `rate` of its pigment in play (concentration x
/// `water`) settles into the fixture layer px where the site is active (`on`), the
/// concentration left is `keep` of it; returns what settled.
[[gnu::always_inline]] inline float settle(float rate, float water, float keep, bool on, float flow, float& flow_out,
                                           float& px)
{
    const float fixed_before = px;
    const float settled = rate * flow * water;
    px = select(on, fixed_before + settled, fixed_before);
    flow_out = select(on, flow * keep, flow);
    return settled;
}

/// h and rho_trim of one site once its constituents have settled `fixed` (h counts).
[[gnu::always_inline]] inline void settled(bool on, float fixed, float r, float& h, float& trim)
{
    const float kept = trim;
    h = select(on, h + fixed, h);
    trim = select(on, kept < r ? r : kept, kept);  // std::max(kept, r)
}

/// Whether some site of [x0, x1) is wet again over a dried wash (pigment_exchange.h's
/// `fold`): only then do the layers under change.
[[gnu::always_inline]] inline bool any_folds(const float* rho, const float* dried, int x0, int x1)
{
    int any = 0;
    for (int x = x0; x < x1; ++x)
        any |= int(rho[x] > 0.f) & int(dried[x] != 0.f);
    return any != 0;
}

/// A palette's N pigments settle and lift over [x0, x1) (exchange_site); Folds: some
/// site of the row folds its wash under (any_folds), else `fold` is false throughout
/// and the layers under stay out of the loop (fold false leaves them as they are: the
/// same bits).
template <bool Folds, int N>
[[gnu::always_inline]] inline void exchange_sites(const float* rho, const float* rho_prev, const float* relief,
                                                  const ExchangeRates* rates, float* const* flow, float* const* px,
                                                  float* const* under, float* h, float* dried, int x0, int x1)
{
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
        const bool fold = Folds && ((rho[x] > 0.f) & (dried[x] != 0.f));
        // (the site's values in locals: through the pointers GCC would reload them after
        // each pigment's stores, which it cannot prove do not alias them)
        const ExchangeSite site = exchange_site(fold, rho[x], relief[x]);
        float settled = h[x];
        each_constituent<N>([&](auto c) __attribute__((always_inline)) {
            float unused = 0.f;  // (no fold: the layer under is neither read nor changed)
            float& below = Folds ? under[c][x] : unused;
            exchange_pigment(site, rates[c], flow[c][x], px[c][x], below, settled);
        });
        h[x] = settled;
    }
    // The dried marks after the step: most rows of most steps change none (all wet, or
    // long dry), and a row left as it is is not written back.
    int changes = 0;
    for (int x = x0; x < x1; ++x) {
        const bool on = (rho_prev[x] > 0.f) | (rho[x] > 0.f);
        changes |= int(dried_after(on, rho[x], dried[x]) != dried[x]);
    }
    if (changes)
        for (int x = x0; x < x1; ++x) {
            const bool on = (rho_prev[x] > 0.f) | (rho[x] > 0.f);
            dried[x] = dried_after(on, rho[x], dried[x]);
        }
}

/// fixture_row for three pigments' constituents (`Ch`: the default ink's, or a palette's
/// of three without the alpha pigment): one loop, each site's rate and settled amount in
/// registers; Directed: the rates from their planes (art direction); Exchange: a
/// palette's three pigments then settle and lift (pigment_exchange.h).
template <Channels Ch, bool Directed, bool Exchange>
[[gnu::always_inline]] inline void fixture_sites(State& st, const InkParams& p, int y, int x0, int x1,
                                                 const float* const* flow_in, float* const* flow_out,
                                                 const ExchangeRates* rates)
{
    constexpr int NC = Ch.count(), glue = Ch.glue(), alpha = Ch.alpha();
    constexpr int pigments = Ch.pigments;
    const float* relief = st.relief.row(y);
    float* under[pigments];
    for (int c = 0; c < pigments; ++c)
        under[c] = Exchange ? st.under[c].row(y) : nullptr;
    float* dried = Exchange ? st.dried.row(y) : nullptr;
    const float mu = p.mu, xi = p.xi, eta = p.eta;
    const float* mu_row = Directed ? p.mu_at->row(y) : nullptr;
    const float* xi_row = Directed ? p.xi_at->row(y) : nullptr;
    const float* eta_row = Directed ? p.eta_at->row(y) : nullptr;
    const float* rho = st.rho.row(y);
    const float* rho_prev = st.rho_prev.row(y);
    const float* evaporated = st.evaporated.row(y);
    float* h = st.h.row(y);
    float* trim = st.rho_trim.row(y);
    const float* in[NC];
    float* out[NC];
    float* px[NC];
    for (int c = 0; c < NC; ++c) {
        in[c] = flow_in[c];
        out[c] = flow_out[c];
        px[c] = st.px[c].row(y);
    }
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
        int active;
        const float rate = Directed ? site_rate(rho[x], rho_prev[x], in[glue][x], evaporated[x], mu_row[x],
                                                xi_row[x], eta_row[x], active)
                                    : site_rate(rho[x], rho_prev[x], in[glue][x], evaporated[x], mu, xi, eta, active);
        const bool on = active != 0;
        const float water = rho[x] + evaporated[x];
        const float keep = suspended_share(rate, water, rho[x]);
        float fixed = 0.f;
        each_constituent<NC>([&](auto c) __attribute__((always_inline)) {
            const float moved = settle(rate, water, keep, on, in[c][x], out[c][x], px[c][x]);
            fixed = select(c != alpha, fixed + moved, fixed);  // h counts matter (pigment, glue), not coverage
        });
        settled(on, fixed, rho[x], h[x], trim[x]);
    }
    if constexpr (Exchange) {
        // Then the palette's pigments, site by site (a loop of its own: in the one above
        // GCC falls back to scalar code); a row where no dried wash is wetted again (most
        // rows of most steps) takes the loop that leaves the layers under alone.
        if (any_folds(rho, dried, x0, x1))
            exchange_sites<true, pigments>(rho, rho_prev, relief, rates, out, px, under, h, dried, x0, x1);
        else
            exchange_sites<false, pigments>(rho, rho_prev, relief, rates, out, px, under, h, dried, x0, x1);
    }
}

}  // namespace

INKPLAY_VECTOR_CLONES
void fixture_row(State& st, const InkParams& p, int y, int x0, int x1, const float* const* flow_in,
                 float* const* flow_out)
{
    const int nc = st.channels.count();
    // No site that held water this step (fixture_rate's inactive sites): nothing
    // settles, the flow pigment stays as it is (the dry tiles around a stroke).
    const float* rho = st.rho.row(y);
    const float* rho_prev = st.rho_prev.row(y);
    int any_active = 0;
    for (int x = x0; x < x1; ++x)
        any_active |= (rho_prev[x] > 0.f) | (rho[x] > 0.f);
    if (!any_active) {
        for (int c = 0; c < nc; ++c)
            if (flow_in[c] != flow_out[c])
                std::copy(flow_in[c] + x0, flow_in[c] + x1, flow_out[c] + x0);
        return;
    }
    const bool directed = p.mu_at || p.xi_at || p.eta_at;
    ExchangeRates rates[Palette::kMaxPigments];
    const int exchanged = exchange_rates(p, rates);
    const bool all_directed = directed && p.mu_at && p.xi_at && p.eta_at;
    if (st.channels == kDefaultChannels && (all_directed || !directed)) {
        if (all_directed && exchanged)
            fixture_sites<kDefaultChannels, true, true>(st, p, y, x0, x1, flow_in, flow_out, rates);
        else if (all_directed)
            fixture_sites<kDefaultChannels, true, false>(st, p, y, x0, x1, flow_in, flow_out, rates);
        else if (exchanged)
            fixture_sites<kDefaultChannels, false, true>(st, p, y, x0, x1, flow_in, flow_out, rates);
        else
            fixture_sites<kDefaultChannels, false, false>(st, p, y, x0, x1, flow_in, flow_out, rates);
        return;
    }
    if (st.channels == kPaletteOfThree && exchanged && (all_directed || !directed)) {
        if (all_directed)
            fixture_sites<kPaletteOfThree, true, true>(st, p, y, x0, x1, flow_in, flow_out, rates);
        else
            fixture_sites<kPaletteOfThree, false, true>(st, p, y, x0, x1, flow_in, flow_out, rates);
        return;
    }
    // (other constituent counts, or some of the rates directed: the rates per site
    // read where they are directed)
    const int alpha = st.channels.alpha();
    const float mu = p.mu, xi = p.xi, eta = p.eta;
    const float *mu_row = site_row(p.mu_at, y), *xi_row = site_row(p.xi_at, y), *eta_row = site_row(p.eta_at, y);
    constexpr int kBlock = 256;
    float rate[kBlock], fixed[kBlock], water[kBlock], keep[kBlock];
    int active[kBlock];  // 0 or 1: an int array vectorises where bool does not
    const float* g = flow_in[st.channels.glue()];
    const float* evaporated = st.evaporated.row(y);
    float* h = st.h.row(y);
    float* trim = st.rho_trim.row(y);
    for (int b0 = x0; b0 < x1; b0 += kBlock) {
        const int n = std::min(kBlock, x1 - b0);
        if (directed) {
            for (int j = 0; j < n; ++j) {
                const int x = b0 + j;
                rate[j] = site_rate(rho[x], rho_prev[x], g[x], evaporated[x], at_site(mu_row, mu, x),
                                    at_site(xi_row, xi, x), at_site(eta_row, eta, x), active[j]);
            }
        } else {
#pragma GCC ivdep
            for (int j = 0; j < n; ++j) {
                const int x = b0 + j;
                rate[j] = site_rate(rho[x], rho_prev[x], g[x], evaporated[x], mu, xi, eta, active[j]);
            }
        }
#pragma GCC ivdep
        for (int j = 0; j < n; ++j) {
            const int x = b0 + j;
            water[j] = rho[x] + evaporated[x];
            keep[j] = suspended_share(rate[j], water[j], rho[x]);
            fixed[j] = 0.f;
        }
        for (int c = 0; c < nc; ++c) {
            const float* pf_in = flow_in[c] + b0;
            float* pf_out = flow_out[c] + b0;
            float* px = st.px[c].row(y) + b0;
            const bool counts = c != alpha;  // h counts matter (pigment, glue), not coverage
#pragma GCC ivdep
            for (int j = 0; j < n; ++j) {
                const float moved = settle(rate[j], water[j], keep[j], active[j] != 0, pf_in[j], pf_out[j], px[j]);
                fixed[j] = select(counts, fixed[j] + moved, fixed[j]);
            }
        }
#pragma GCC ivdep
        for (int j = 0; j < n; ++j)
            settled(active[j] != 0, fixed[j], rho[b0 + j], h[b0 + j], trim[b0 + j]);
        if (exchanged) {
            float* dried = st.dried.row(y) + b0;
            int fold[kBlock];
#pragma GCC ivdep
            for (int j = 0; j < n; ++j)
                fold[j] = int(rho[b0 + j] > 0.f) & int(dried[j] != 0.f);
            for (int c = 0; c < exchanged; ++c) {
                float* pf_out = flow_out[c] + b0;
                float* px = st.px[c].row(y) + b0;
                float* under = st.under[c].row(y) + b0;
                const float* relief = st.relief.row(y) + b0;
                const ExchangeRates r = rates[c];
#pragma GCC ivdep
                for (int j = 0; j < n; ++j)
                    exchange_pigment(exchange_site(fold[j] != 0, rho[b0 + j], relief[j]), r, pf_out[j], px[j],
                                     under[j], h[b0 + j]);
            }
#pragma GCC ivdep
            for (int j = 0; j < n; ++j)
                dried[j] = dried_after(active[j] != 0, rho[b0 + j], dried[j]);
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
