// The transport's invariant (docs/model.md "Conservative transport"): the total of every
// constituent (each pigment of a palette, the glue, the alpha pigment) in the surface,
// the flow, the fixture and the glazing layer changes in a step only by what the frame
// deposits; on a closed canvas nothing leaves. Fast and plain paths, 1 and 2 threads,
// several tilings, the default ink and palettes of 1, 3 and 6 pigments.

#include "sim/pigment/palette_fit.h"
#include "sim/pigment/pigments.h"
#include "sim_helpers.h"

#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <memory>
#include <string>

using namespace inkplay;
using namespace inkplay::test;

namespace {

/// Constituent c's total amount: concentration x water in the surface and the flow,
/// plus what settled (this wash's and the layer under), in double, in a fixed order.
double amount(const sim::State& st, int c)
{
    double total = 0;
    for (int y = 0; y < st.height(); ++y)
        for (int x = 0; x < st.width(); ++x) {
            total += double(st.ps[c].at(x, y)) * st.s.at(x, y) + double(st.pf[c].at(x, y)) * st.rho.at(x, y)
                     + st.px[c].at(x, y);
            if (!st.under.empty() && c < int(st.under.size()))
                total += st.under[c].at(x, y);
        }
    return total;
}

double deposited(const sim::Stamp& stamp, int c)
{
    double total = 0;
    for (int y = 0; y < stamp.height(); ++y)
        for (int x = 0; x < stamp.width(); ++x)
            total += double(stamp.conc[c].at(x, y)) * stamp.water.at(x, y);
    return total;
}

sim::InkParams with_palette(sim::InkParams p, int pigments)
{
    if (pigments == 0)
        return p;
    const char* names[] = {"french-ultramarine", "burnt-umber", "hansa-yellow",
                           "quinacridone-rose", "phthalo-green", "indian-red"};
    auto palette = std::make_shared<sim::Palette>();
    for (int i = 0; i < pigments; ++i)
        palette->pigments.push_back(*sim::find_pigment(names[i]));
    p.palette = palette;
    p.pigment_rate = 0.5f;
    return p;
}

struct Run {
    bool reference;
    int threads, tile_w, tile_h;
    int pigments;  ///< 0: the default ink (C, M, Y, glue, alpha); else a palette's
    bool periodic = false;  ///< the canvas wraps around, and the strokes lie across its corner
};

std::string name(const Run& r)
{
    return std::string(r.reference ? "plain" : "fast") + ", " + std::to_string(r.threads) + " threads, tiles "
           + std::to_string(r.tile_w) + "x" + std::to_string(r.tile_h) + ", "
           + (r.pigments ? std::to_string(r.pigments) + " pigments" : std::string("the default ink"))
           + (r.periodic ? ", periodic" : "");
}

/// Two strokes (the second on the wet first) and 300 steps on the default paper; every
/// step's change of every constituent against what the frame deposited.
void check_conserved(const Run& r)
{
    INFO(name(r));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, r.threads);
    const sim::Channels channels = r.pigments ? sim::Channels{r.pigments, false} : sim::Channels{};
    const int w = 90, h = 70;
    sim::InkParams p = with_palette(default_params(), r.pigments);
    p.epsilon_s = 0.004f;  // (a part of it dries within the scene)
    sim::Simulation sim(w, h, p, channels);
    sim.set_reference_path(r.reference);
    sim.set_tiling(r.tile_w, r.tile_h);
    textured_paper(sim);
    sim.mutable_state().periodic = r.periodic;
    const int nc = channels.count();
    std::vector<double> before(nc);
    for (int c = 0; c < nc; ++c)
        before[c] = amount(sim.state(), c);
    double worst = 0;
    for (int step = 0; step < 300; ++step) {
        std::vector<double> added(nc, 0.0);
        if (step == 0 || step == 60) {
            // (on a periodic canvas, at its corner: the ink flows across every wrapped edge)
            const float cx = r.periodic ? (step ? 15.f : 6.f) : (step ? 52.f : 38.f);
            const float cy = r.periodic ? (step ? 12.f : 5.f) : (step ? 40.f : 33.f);
            const sim::Stamp stamp = disc_stamp_with(channels, w, h, cx, cy, 14, 2.f);
            sim.deposit(stamp);
            for (int c = 0; c < nc; ++c)
                added[c] = deposited(stamp, c);
        }
        sim.step();
        for (int c = 0; c < nc; ++c) {
            const double now = amount(sim.state(), c), expected = before[c] + added[c];
            const double change = std::fabs(now - expected) / expected;
            worst = std::max(worst, change);
            if (change > 1e-5) {
                FAIL_CHECK("step " << step + 1 << ", constituent " << c << ": " << now << " where " << expected
                                   << " was deposited (relative " << change << ")");
                return;
            }
            before[c] = now;
        }
    }
    MESSAGE(name(r) << ": the largest change in a step " << worst);
}

}  // namespace

TEST_CASE("every_constituent_is_conserved_step_by_step")
{
    for (bool reference : {false, true})
        for (int threads : {1, 2})
            check_conserved({reference, threads, sim::Simulation::kTileWidth, sim::Simulation::kTileHeight, 0});
    check_conserved({false, 2, 16, 16, 0});
    check_conserved({false, 2, 7, 5, 0});
    check_conserved({true, 2, 7, 5, 0});
    // a wrapping canvas: the links across its edges, whose donors' shares the tiles on
    // both sides work out (transport.cpp's tile_shares)
    check_conserved({false, 2, sim::Simulation::kTileWidth, sim::Simulation::kTileHeight, 0, true});
    check_conserved({true, 2, 16, 16, 0, true});
    for (int pigments : {1, 3, 6}) {
        check_conserved({false, 2, sim::Simulation::kTileWidth, sim::Simulation::kTileHeight, pigments});
        check_conserved({true, 2, 16, 16, pigments});
    }
}

TEST_CASE("a_dried_drop_holds_what_was_deposited")
{
    // Over a whole drying the settled total equals the deposit to 0.1 %: the transport
    // neither makes pigment where concentrations are high nor loses it.
    for (bool reference : {false, true}) {
        INFO((reference ? "plain" : "fast"));
        const int w = 96, h = 96;
        sim::InkParams p = default_params();
        sim::Simulation sim(w, h, p);
        sim.set_reference_path(reference);
        textured_paper(sim);
        const sim::Stamp stamp = disc_stamp(w, h, 48.3f, 47.6f, 20, 1.5f);
        sim.deposit(stamp);
        int steps = 0;
        while ((count_above(sim.state().rho, 0.f) + count_above(sim.state().s, 0.f)) > 0 && steps < 6000) {
            sim.step();
            ++steps;
        }
        REQUIRE(steps < 6000);
        for (int c = 0; c < sim.state().channels.count(); ++c) {
            const double settled = sum(sim.state().px[c]), put = deposited(stamp, c);
            MESSAGE("constituent " << c << ": settled / deposited " << settled / put << " after " << steps << " steps");
            CHECK(std::fabs(settled / put - 1) < 1e-3);
        }
    }
}
