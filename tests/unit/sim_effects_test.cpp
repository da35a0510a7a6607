// The effects' laws: stain size, darkened boundary, fixture rate.

#include "sim/render.h"
#include "sim_helpers.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace inkplay;
using namespace inkplay::test;

namespace {

/// Final stain: runs a disc until dry (or `steps`) and returns the fixture plane.
image::Plane stain(sim::InkParams p, float water, float glue = 0.3f, int steps = 900)
{
    sim::Simulation sim(96, 96, p);
    textured_paper(sim, 3);
    sim.deposit(disc_stamp(96, 96, 48, 48, 12, water, 0.6f, glue));
    for (int i = 0; i < steps && count_above(sim.state().rho, 0.f) + count_above(sim.state().s, 0.f); ++i)
        sim.step();
    return sim.state().px[0];
}

int area(const image::Plane& px) { return count_above(px, 0.02f); }

/// Mean fixture within 2 sites of the visible stain's edge over the mean further
/// inside. Visible: at least a quarter of the pigment the ink carried (0.6).
double boundary_ratio(const image::Plane& px)
{
    const int w = px.width(), h = px.height();
    auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && px.at(x, y) > 0.15f; };
    double band = 0, inner = 0;
    int nb = 0, ni = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!in(x, y))
                continue;
            int d = 99;  // Chebyshev distance to the outside, up to 6
            for (int r = 1; r <= 6 && d == 99; ++r)
                for (int dy = -r; dy <= r && d == 99; ++dy)
                    for (int dx = -r; dx <= r; ++dx)
                        if (!in(x + dx, y + dy)) {
                            d = r;
                            break;
                        }
            if (d <= 2)
                band += px.at(x, y), ++nb;
            else if (d == 99)
                inner += px.at(x, y), ++ni;
        }
    REQUIRE(nb > 0);
    REQUIRE(ni > 0);
    return (band / nb) / (inner / ni);
}

}  // namespace

TEST_CASE("more_water_gives_a_larger_stain")
{
    const sim::InkParams p = default_params();
    const int small = area(stain(p, 1.f)), large = area(stain(p, 2.5f));
    MESSAGE("stain area: water 1 -> " << small << ", water 2.5 -> " << large);
    CHECK(large > small * 1.2);
}

TEST_CASE("a_larger_q1_or_more_glue_blocking_gives_a_smaller_stain")
{
    sim::InkParams p = default_params();
    const int base = area(stain(p, 2.5f));
    sim::InkParams high_q1 = p;
    high_q1.q[0] = 2.f * p.q[0];
    sim::InkParams gluey = p;
    gluey.k[3] = 3.f * p.k[3];
    const int with_q1 = area(stain(high_q1, 2.5f)), with_glue = area(stain(gluey, 2.5f, 0.6f));
    MESSAGE("stain area: base " << base << ", 2 q1 " << with_q1 << ", 3 k4 and 2 glue " << with_glue);
    CHECK(with_q1 < base);
    CHECK(with_glue < base);
}

TEST_CASE("boundary_evaporation_darkens_the_rim_from_moxis_published_rate_on")
{
    // Water that evaporates leaves its pigment; where the sides of the stain face dry
    // paper more evaporates, the water that replaces it brings pigment, and the rim
    // darkens: more with more, from MoXi's published 5e-5 on; at the default (0.02)
    // the band is darker than the inside. Without it, the light fringe: pigment lags
    // behind the spreading water. (The transport conserves pigment: the rim gathers
    // what the flow brings, no more.)
    sim::InkParams p = default_params();
    std::vector<double> ratios;
    for (float e : {0.f, 5e-5f, 0.005f, 0.02f, 0.05f}) {
        p.epsilon_b = e;
        ratios.push_back(boundary_ratio(stain(p, 2.5f)));
        MESSAGE("darkened-boundary ratio at epsilonB " << e << ": " << ratios.back());
    }
    CHECK(ratios[0] < 1.0);
    CHECK(ratios[3] > 1.0);
    for (size_t i = 1; i < ratios.size(); ++i)
        CHECK(ratios[i] > ratios[i - 1]);
}

TEST_CASE("the_fixture_rate_obeys_moxi")
{
    const sim::InkParams p = default_params();
    for (float rho_prev : {0.05f, 0.3f, 1.f}) {
        float last = 2.f;
        for (float rho = 0.f; rho <= rho_prev; rho += rho_prev / 16) {
            const float F = sim::fixture_rate(rho_prev, rho, 0.1f, 0.f, p);
            CHECK(F >= p.eta);
            CHECK(F <= 1.f);
            CHECK(F <= last + 1e-7f);  // never rises with rho
            last = F;
            float last_glue = 0.f;
            for (float glue : {0.f, 0.1f, 0.3f, 0.8f}) {  // never falls with glue
                const float G = sim::fixture_rate(rho_prev, rho, glue, 0.f, p);
                CHECK(G >= last_glue - 1e-7f);
                last_glue = G;
            }
        }
        CHECK(sim::fixture_rate(rho_prev, 0.f, 0.1f, 0.f, p) == 1.f);  // dry: everything settles
    }
}

namespace {

/// A frame-filling wash (the canvas walls bounce it back: no front), run until dry; the fixture's first pigment
/// and how much of it the wash deposited.
image::Plane dried_wash(sim::InkParams p, bool blank, double& deposited)
{
    const int n = 64;
    sim::Simulation sim(n, n, p);
    if (blank)
        uniform_paper(sim, 1.f);
    else
        textured_paper(sim, 5);
    const sim::Stamp wash = disc_stamp(n, n, n / 2, n / 2, float(n), 0.5f);
    deposited = sum(wash.water) * 0.6;
    sim.deposit(wash);
    for (int i = 0; i < 4000 && count_above(sim.state().rho, 0.f) + count_above(sim.state().s, 0.f); ++i)
        sim.step();
    CHECK(count_above(sim.state().rho, 0.f) == 0);
    return sim.state().px[0];
}

double texture(const image::Plane& px)
{
    const double mean = sum(px) / (double(px.width()) * px.height());
    double var = 0;
    for (int y = 0; y < px.height(); ++y)
        for (int x = 0; x < px.width(); ++x)
            var += (px.at(x, y) - mean) * (px.at(x, y) - mean);
    return std::sqrt(var / (double(px.width()) * px.height())) / mean;
}

}  // namespace

TEST_CASE("pigment settles faster on fibres: a dried wash shows the paper, keeps its pigment, and blank stays MoXi's")
{
    // fibre_settling(): 1 on fibres, 1 - fibreFixture in the voids, over its mean on the
    // paper, so eta stays the paper's mean rate.
    for (float mean : {0.3f, 0.43f, 1.f}) {
        CHECK(sim::fibre_settling(0.3f, 1.f, mean) > sim::fibre_settling(0.3f, 0.f, mean));
        CHECK(sim::fibre_settling(0.3f, mean, mean) == doctest::Approx(1.f));
    }
    CHECK(sim::fibre_settling(0.3f, 1.f, 1.f) == 1.f);  // blank paper: exactly MoXi's rate
    sim::InkParams p = default_params();
    REQUIRE(p.fibre_fixture > 0.f);
    sim::InkParams none = p;
    none.fibre_fixture = 0.f;
    double deposited = 0;
    const double with = texture(dried_wash(p, false, deposited));
    const image::Plane dried = dried_wash(p, false, deposited);
    const double without = texture(dried_wash(none, false, deposited));
    MESSAGE("wash texture std / mean: " << with << " with fibreFixture " << p.fibre_fixture << ", " << without
                                        << " without");
    CHECK(with > 2 * without);
    CHECK(with > 0.02);
    CHECK(sum(dried) == doctest::Approx(deposited).epsilon(1e-4));  // no pigment made or lost
    // On blank paper (G = 1 everywhere) the rate is MoXi's: the same bits either way.
    const image::Plane blank = dried_wash(p, true, deposited), blank_none = dried_wash(none, true, deposited);
    bool same = true;
    for (int y = 0; y < blank.height(); ++y)
        for (int x = 0; x < blank.width(); ++x)
            same &= blank.at(x, y) == blank_none.at(x, y);
    CHECK(same);
}

TEST_CASE("boundary_trimming_leaves_bare_paper_where_only_a_trace_of_water_reached")
{
    sim::InkParams p = default_params();
    sim::Simulation sim(96, 96, p);
    textured_paper(sim, 3);
    sim.deposit(disc_stamp(96, 96, 48, 48, 12, 2.5f));
    for (int i = 0; i < 200; ++i)
        sim.step();
    const sim::Rendered plain = sim::render(sim.state(), p);
    p.boundary_trimming = true;
    p.trim_scale = 0.5f;  // trims every site that held less than ~0.25 water
    const sim::Rendered trimmed = sim::render(sim.state(), p);
    auto inked_sites = [](const sim::Rendered& r) {  // any channel darker than the white paper
        int n = 0;
        for (int y = 0; y < r.rgba[0].height(); ++y)
            for (int x = 0; x < r.rgba[0].width(); ++x)
                n += r.rgba[0].at(x, y) < 1.f || r.rgba[1].at(x, y) < 1.f || r.rgba[2].at(x, y) < 1.f;
        return n;
    };
    const int inked = inked_sites(plain), kept = inked_sites(trimmed);
    MESSAGE("inked sites: " << inked << ", after trimming " << kept);
    CHECK(kept < inked);
    CHECK(kept > inked / 4);
    // the centre, which was soaked, is untouched
    CHECK(trimmed.rgba[0].at(48, 48) == plain.rgba[0].at(48, 48));
    CHECK(plain.rgba[0].at(48, 48) < 1.f);
}
