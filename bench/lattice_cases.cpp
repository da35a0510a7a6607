#include "lattice_cases.h"

#include "anchor_lbm.h"
#include "measure.h"

#include "sim/step/fast/kernels.h"
#include "sim/step/traffic.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace inkplay::bench {

namespace {

/// A case's step with what it steps kept alive (to be timed in turns with another), and
/// the bytes a site it moves.
struct Stepper {
    std::function<void()> step;
    double bytes = 0;
};

/// The anchor (anchor_lbm.h) on the fully wet state's lattice and paper: first its two
/// versions compared bit for bit on a small canvas (the bench stops if they differ),
/// then the fused one's step.
Stepper anchor_stepper(int w, int h, bool quick)
{
    auto state_of = [](const sim::Simulation& sim) {
        const sim::State& st = sim.state();
        AnchorState a;
        a.f = sim::Plane(st.width(), 9 * st.height());
        for (int y = 0; y < st.height(); ++y)
            for (int i = 0; i < sim::d2q9::q; ++i)
                std::copy(st.f[size_t(i)].row(y), st.f[size_t(i)].row(y) + st.width(), a.f.row(9 * y + i));
        a.rho = st.rho, a.ux = st.ux, a.uy = st.uy, a.kappa = st.kappa, a.relief = st.relief;
        return a;
    };
    const sim::InkParams ip = bench_params();
    AnchorParams p;
    p.rho0 = ip.rho0, p.alpha = ip.alpha, p.omega = ip.omega, p.speed_limit = sim::kMaxLatticeSpeed;
    p.epsilon_s = ip.epsilon_s, p.epsilon_b = ip.epsilon_b, p.epsilon_relief = ip.epsilon_relief;
    p.speed_scale = ip.speed_scale;
    {
        // (a stain, not a flood: dry sites, edges facing dry paper, evaporation at work)
        sim::Simulation small =
            wet_simulation(72, 58, [](int x, int y) { return (x - 30) * (x - 30) + (y - 28) * (y - 28) < 400; });
        AnchorParams checked = p;
        checked.epsilon_s = 2e-4f, checked.epsilon_b = 1e-3f;
        const std::string differs = anchor_self_check(state_of(small), checked, quick ? 20 : 60);
        if (!differs.empty())
            throw std::runtime_error("the anchor's fused sweep is not its plain version: " + differs);
    }
    struct Both {
        AnchorState a, b;
    };
    auto both = std::make_shared<Both>();
    both->a = state_of(wet_simulation(w, h, [](int, int) { return true; }));
    both->b = both->a;
    // Read: f, kappa, relief, the starting rho; written: f, rho, ux, uy.
    return {[both, p] {
                constexpr int band = 16;
                AnchorState &a = both->a, &b = both->b;
                fused_step(a, b, p, band);
                std::swap(a.f, b.f), std::swap(a.rho, b.rho), std::swap(a.ux, b.ux), std::swap(a.uy, b.uy);
            },
            (9 + 3 + 9 + 3) * 4.0};
}

/// Plain LBM: collision, streaming (no blocking) and the macroscopic update alone, as
/// the fast path runs them (or the plain phases, --reference).
Stepper lbm_stepper(int w, int h)
{
    struct Lbm {
        sim::Simulation sim;
        sim::Scratch scratch; // the plain pull's second lattice
        std::vector<sim::fast::TileRow> bands;
    };
    auto lbm = std::make_shared<Lbm>(Lbm{wet_simulation(w, h, [](int, int) { return true; }), {}, {}});
    sim::State& st = lbm->sim.mutable_state();
    st.kappa.fill(0.f);
    st.pinned.fill(0);
    if (g_reference)
        lbm->scratch.need_lattice(w, h);
    lbm->scratch.transport.need(w, h);  // (streaming records the links' water for the transport)
    lbm->scratch.need_dry_share(w, h);  // (a wet sheet: no dry paper near any site, edge_band.h)
    // The fast path's passes must see the same bands: fixed ones, whole rows of 16.
    for (int y = 0; y < h; y += 16) {
        sim::fast::TileRow band;
        band.ty = y / 16;
        band.tiles = {sim::Tile{0, w, y, std::min(h, y + 16)}};
        band.index = {0};
        lbm->bands.push_back(band);
    }
    double bytes = 0;
    for (const auto& phase : sim::step_traffic({}, false))
        if (g_reference && (phase.phase == "collide" || phase.phase == "stream" || phase.phase == "macroscopic"))
            bytes += phase.total();
    if (!g_reference) {  // sim/step/traffic.cpp's accounting of the fast sweep, without blocking, bands of 16 rows
        const double f = 4, q = sim::d2q9::q, mask = 1, band = 16;
        bytes += f + f + mask + q * f  // the sweep reads rho (collision), kappa, pinned, f
                 + q * f               // f in place
                 + 2 * 3 * f;          // rho, ux, uy fresh (and their write-allocate)
        bytes += (f + 2 * q * f) / band;                  // the bands' last rows collided apart
        bytes += (q * f + q * f + 2 * 3 * f) / band;      // and their macroscopic update
    }
    return {[lbm, w, h] {
                sim::State& st = lbm->sim.mutable_state();
                const sim::InkParams& p = lbm->sim.params();
                auto rows = [&](auto&& phase) {  // bands of 16 rows, as the tile scheduler cuts them
                    tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& r) {
                        sim::TileBooks books;
                        phase(sim::Tile{0, w, r.begin(), r.end()}, books);
                    });
                };
                auto for_each_band = [&](auto&& phase) {
                    tbb::parallel_for(size_t(0), lbm->bands.size(), [&](size_t b) {
                        sim::TileBooks books;
                        phase(lbm->bands[b], books);
                    });
                };
                if (g_reference) {  // the plain phases, one pass each
                    rows([&](sim::Tile t, sim::TileBooks&) { sim::collide(st, p, t); });
                    rows([&](sim::Tile t, sim::TileBooks&) { sim::stream(st, p, lbm->scratch, t); });
                    std::swap(st.f, lbm->scratch.f);
                    rows([&](sim::Tile t, sim::TileBooks& b) { sim::macroscopic(st, p, lbm->scratch.dry_share, t, b); });
                } else {  // as the fast path runs them: one sweep per band, its last row apart
                    for_each_band([&](const sim::fast::TileRow& band, sim::TileBooks&) {
                        sim::fast::collide(st, p, sim::fast::last_row(band.tiles[0]));
                    });
                    const auto lattice = sim::fast::streamed_lattice(st);
                    for_each_band([&](const sim::fast::TileRow& band, sim::TileBooks& b) {
                        sim::fast::stream_band(st, lbm->scratch.transport.flux, p, lattice, st.rho_prev, lbm->scratch.dry_share,
                                               band, &b, false);
                    });
                    for_each_band([&](const sim::fast::TileRow& band, sim::TileBooks& b) {
                        sim::fast::macroscopic(st, lattice, st.rho_prev, p, lbm->scratch.dry_share,
                                               sim::fast::last_row(band.tiles[0]), b);
                    });
                    sim::fast::rename_streamed_planes(st);
                    std::swap(st.rho, st.rho_prev);
                }
            },
            bytes};
}

}  // namespace

/// The `lbm` case and the anchor at w x h, timed in turns (a step of each a round, or
/// enough steps for ~20 million site updates on a small canvas): the lbm case's ratio
/// to the anchor is the median of the rounds' ratios, with its quartiles.
std::vector<Result> lbm_cases(int w, int h, int threads, bool quick)
{
    const Stepper anchor = anchor_stepper(w, h, quick), lbm = lbm_stepper(w, h);
    const int per_round = quick ? 1 : std::max(1, int(2e7 / (double(w) * h)));
    const InTurns t = in_turns({anchor.step, lbm.step}, quick ? 3 : 24, per_round);
    const auto ratio = quartiles(t.ratios[1]);
    Result l = make("lbm", w, h, threads, median(t.times[1]), lbm.bytes);
    // (the ratio of rates: the anchor's time over the lbm case's)
    l.note = OIIO::Strutil::fmt::format("  ({:.2f} of the anchor, quartiles {:.2f}-{:.2f}, {} rounds in turns)",
                                        1 / ratio[1], 1 / ratio[2], 1 / ratio[0], t.ratios[1].size());
    Result a = make("anchor", w, h, threads, median(t.times[0]), anchor.bytes);
    a.note = "  (fused sweep, bands of 16 rows, the same bits as its plain version; no software prefetch (nothing on "
             "the machines measured), no streaming stores)";
    return {l, a};
}

/// #12's second measure: the full step at HD against the anchor's rate at 4K, timed in
/// turns (a step of the anchor, then four of the HD step: about the same time): the
/// median of the rounds' ratios of rates, with its quartiles.
std::string full_against_anchor(bool quick)
{
    const int w = quick ? 192 : 1920, h = quick ? 108 : 1080, aw = quick ? 384 : 3840, ah = quick ? 216 : 2160;
    const Stepper anchor = anchor_stepper(aw, ah, quick);
    sim::Simulation sim = wet_simulation(w, h, [](int, int) { return true; });
    const InTurns t = in_turns({anchor.step, [&] { sim.step(); }}, quick ? 3 : 24, 4);
    std::vector<double> rates;  // (the full step's sites a second over the anchor's)
    for (double r : t.ratios[1])
        rates.push_back(double(w) * h / (double(aw) * ah) / r);
    const auto q = quartiles(rates);
    return OIIO::Strutil::fmt::format("  ({:.2f} of the anchor's rate at {}x{}, quartiles {:.2f}-{:.2f}, {} rounds in "
                                      "turns)",
                                      q[1], aw, ah, q[0], q[2], rates.size());
}

}  // namespace inkplay::bench
