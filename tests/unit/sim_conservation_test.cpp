// Laws of the model (docs/model.md "Properties tested"): water, density, fixture.

#include "common/error.h"
#include "sim_helpers.h"

#include <doctest/doctest.h>

using namespace inkplay;
using namespace inkplay::test;

TEST_CASE("water_is_conserved_without_evaporation_whatever_the_textures")
{
    sim::InkParams p = default_params();
    p.epsilon_s = p.epsilon_b = 0.f;
    sim::Simulation sim(72, 64, p);
    textured_paper(sim);
    sim.deposit(disc_stamp(72, 64, 30, 28, 12, 2.f));
    const double before = sim.total_water();
    for (int i = 0; i < 3000; ++i)
        sim.step();
    const double after = sim.total_water();
    CHECK(count_above(sim.state().rho, 0.f) > 500);  // it did spread
    // Exact in arithmetic; in float the update rounds with a slight bias, about 0.1
    // float epsilon of the total per step (measured). A lost or doubled link shows
    // up at 1e-3 or more within a few steps.
    CHECK(std::fabs(after - before) / before < 1e-4);
}

TEST_CASE("evaporated_water_equals_what_the_evaporation_terms_removed")
{
    sim::InkParams p = default_params();
    p.epsilon_s = 0.002f;
    p.epsilon_b = 0.3f;
    sim::Simulation sim(64, 64, p);
    sim.count_evaporation(true);
    textured_paper(sim);
    sim.deposit(disc_stamp(64, 64, 32, 32, 10, 2.f));
    double removed = 0;
    const double before = sim.total_water();
    for (int i = 0; i < 400; ++i) {
        sim.step();
        removed += sim.last_evaporation().surface + sim.last_evaporation().boundary;
    }
    CHECK(sim.last_evaporation().boundary >= 0);
    CHECK(removed > 0.1 * before);
    CHECK(std::fabs(before - sim.total_water() - removed) / before < 2e-5);
}

TEST_CASE("evaporation_is_counted_only_when_asked")
{
    // (the count costs the step; only the books above read it)
    sim::InkParams p = default_params();
    p.epsilon_s = 0.002f;
    sim::Simulation sim(32, 32, p);
    sim.deposit(disc_stamp(32, 32, 16, 16, 6, 2.f));
    sim.step();
    CHECK_THROWS(sim.last_evaporation());
    sim.count_evaporation(true);
    sim.step();
    CHECK(sim.last_evaporation().surface > 0);
}

TEST_CASE("density_stays_non_negative_and_the_fixture_never_decreases")
{
    sim::InkParams p = default_params();
    sim::Simulation sim(80, 80, p);
    textured_paper(sim);
    sim.deposit(disc_stamp(80, 80, 40, 40, 14, 2.5f));
    image::Plane last_px = sim.state().px[0];
    for (int i = 0; i < 300; ++i) {
        sim.step();
        const auto& st = sim.state();
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 80; ++x) {
                REQUIRE(st.rho.at(x, y) >= -1e-6f);
                REQUIRE(st.px[0].at(x, y) >= last_px.at(x, y));
            }
        last_px = st.px[0];
    }
}

TEST_CASE("all_pigment_ends_in_the_fixture_once_dry")
{
    sim::InkParams p = default_params();
    p.epsilon_s = 0.01f;
    sim::Simulation sim(64, 64, p);
    textured_paper(sim);
    sim.deposit(disc_stamp(64, 64, 32, 32, 10, 2.f));
    int steps = 0;
    while (count_above(sim.state().rho, 0.f) + count_above(sim.state().s, 0.f) > 0 && steps < 3000) {
        sim.step();
        ++steps;
    }
    REQUIRE(steps < 3000);
    for (int c = 0; c < sim.state().channels.count(); ++c)
        CHECK(count_above(sim.state().pf[c], 0.f) == 0);
    CHECK(count_above(sim.state().px[0], 0.05f) > 300);
}

TEST_CASE("the_numerical_guard_names_the_step_and_the_site")
{
    sim::Simulation sim(32, 32, default_params());
    sim.deposit(disc_stamp(32, 32, 24, 24, 4, 1.f));
    sim.step();
    sim.mutable_state().f[2].at(3, 2) = std::nanf("");  // on dry paper, far from the ink
    try {
        sim.step();
        FAIL("no error for a NaN distribution");
    } catch (const Error& e) {
        CHECK(e.kind() == ErrorKind::numerical);
        const std::string what = e.what();
        CHECK(what.find("step 2") != std::string::npos);
        CHECK(what.find("(3, 2)") != std::string::npos);
        CHECK(what.find("omega") != std::string::npos);
    }
}
