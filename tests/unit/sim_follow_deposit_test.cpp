// Moving shots (docs/model.md "Moving shots", "The deposit"): temporal follow's
// deposit on carried paper: only where it lacks coverage, and the refresh.

#include "carry_helpers.h"

#include <doctest/doctest.h>

#include <algorithm>

using namespace inkplay;
using namespace inkplay::test;

TEST_CASE("follow_deposits_water_only_where_the_carried_paper_lacks_coverage")
{
    const int w = 32, h = 8;
    sim::Simulation sim(w, h, default_params());
    uniform_paper(sim);
    sim.mutable_state().carry_along();
    sim::State& st = sim.mutable_state();
    // The left half was covered by last frame's ink, the right half is new.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w / 2; ++x)
            st.carried->coverage.at(x, y) = 1.f;
    sim::Stamp stamp = disc_stamp(w, h, 16, 4, 100, 2.f); // covers everything, alpha 1
    image::Plane alpha(w, h);
    alpha.fill(1.f);
    sim::follow_deposit(st, stamp, alpha, 0.25f);
    CHECK(stamp.water.at(3, 4) == 0.f);  // covered: no water again
    CHECK(stamp.water.at(20, 4) == 2.f); // new: the frame's water
    CHECK(st.carried->coverage.at(20, 4) == 1.f);
}

TEST_CASE("a_silhouette_the_carry_moved_a_fraction_of_a_site_is_not_inked_again_but_what_comes_into_view_is")
{
    // A disc covered last frame, carried 1.5 sites right (its coverage's edge blurred by
    // the bilinear carry), and this frame's disc, where it went: along one side the
    // carried coverage reads a little under the frame's alpha. Counted as new paper, that
    // sliver takes water every frame (a dark line round a moving object).
    const int w = 48, h = 32;
    auto deposited = [&](bool moved, bool uncovered) {
        sim::Simulation sim(w, h, default_params());
        uniform_paper(sim);
        sim::State& st = sim.mutable_state();
        st.carry_along();
        const sim::Stamp before = disc_stamp(w, h, 20, 16, 8, 1.f);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                st.carried->coverage.at(x, y) = before.conc[4].at(x, y);
        sim::carry_state(st, sheared(w, h, 1.5f, 0.f), sim::CarryRules{}); // (bilinear: follow/lag.h)
        if (!moved) {
            st.carried->moved_x.fill(0.f);
            st.carried->moved_y.fill(0.f);
        }
        if (uncovered)
            st.carried->coverage.at(21, 16) = 0.f; // as fresh paper that came into view
        sim::Stamp stamp = disc_stamp(w, h, 21.5f, 16, 8, 2.f);
        const image::Plane alpha = stamp.conc[4];
        sim::follow_deposit(st, stamp, alpha, 0.45f);
        double water = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                water += stamp.water.at(x, y);
        return std::pair(water, stamp.water.at(21, 16));
    };
    const double sliver = deposited(false, false).first, held = deposited(true, false).first;
    CHECK(sliver > 5.0);         // (measured: 8.6, 2 % of the disc's water, every frame)
    CHECK(held < 0.1 * sliver);  // the frame's own edge, not the carry's blur
    CHECK(deposited(true, true).second == 2.f);  // fresh paper in view takes all the frame's water
}

TEST_CASE("follow_relaxes_covered_ink_toward_the_frames_colour_by_the_refresh_rate")
{
    const int w = 8, h = 8;
    auto relaxed = [&](float rate) {
        sim::Simulation sim(w, h, default_params());
        uniform_paper(sim);
        sim::State& st = sim.mutable_state();
        st.carry_along();
        const int a = st.channels.alpha();
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                st.carried->coverage.at(x, y) = 1.f;
                st.px[a].at(x, y) = 0.5f; // settled ink of alpha pigment 0.5, colour 0.8 / 0.5
                st.px[0].at(x, y) = 0.4f;
            }
        sim::Stamp stamp = disc_stamp(w, h, 4, 4, 100, 2.f, 0.2f); // the frame's C = 0.2
        image::Plane alpha(w, h);
        alpha.fill(1.f);
        sim::follow_deposit(st, stamp, alpha, rate);
        return st.px[0].at(4, 4);
    };
    CHECK(relaxed(0.f) == 0.4f);
    // toward colour x alpha pigment = 0.2 x 0.5 = 0.1 by a quarter: 0.4 + 0.25 (0.1 - 0.4)
    CHECK(relaxed(0.25f) == doctest::Approx(0.325f));
    CHECK(relaxed(1.f) == doctest::Approx(0.1f));
}
