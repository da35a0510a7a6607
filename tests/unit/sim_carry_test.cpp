// Moving shots (docs/model.md "Moving shots"): carrying a state along a motion field
// (sim/follow/carry.h), by whole sites where it is one translation (sim/follow/lag.h).

#include "sim/pigment/palette_fit.h"
#include "sim/pigment/pigments.h"
#include "sim/follow/warp.h"
#include "carry_helpers.h"

#include <doctest/doctest.h>

#include <algorithm>

using namespace inkplay;
using namespace inkplay::test;

TEST_CASE("a_still_carry_changes_no_bit_of_the_state")
{
    sim::Simulation sim = wet_disc(48, 40);
    const sim::State before = sim.state();
    sim::carry_state(sim.mutable_state(), translation(48, 40, 0.f, 0.f), {});
    std::vector<std::string> differ;
    const sim::State& after = sim.state();
    sim::for_each_plane(before, [&](const std::string& name, const image::Plane& p) {
        sim::for_each_plane(after, [&](const std::string& other, const image::Plane& q) {
            if (name == other && !same_bits(p, q))
                differ.push_back(name);
        });
    });
    CHECK_MESSAGE(differ.empty(), (differ.empty() ? std::string() : differ[0]));
}

TEST_CASE("an_integer_translation_carries_ink_water_and_paper_exactly")
{
    sim::Simulation sim = wet_disc(48, 40);
    const sim::State before = sim.state();
    sim::carry_state(sim.mutable_state(), translation(48, 40, 5.f, 2.f), {});
    const sim::State& after = sim.state();
    for (int y = 2; y < 40; ++y)
        for (int x = 5; x < 48; ++x) {
            REQUIRE(after.s.at(x, y) == before.s.at(x - 5, y - 2));
            REQUIRE(after.rho.at(x, y) == before.rho.at(x - 5, y - 2));
            REQUIRE(after.f[3].at(x, y) == before.f[3].at(x - 5, y - 2));
            REQUIRE(after.px[1].at(x, y) == before.px[1].at(x - 5, y - 2));
            REQUIRE(after.grain.at(x, y) == before.grain.at(x - 5, y - 2)); // the paper went along
            REQUIRE(after.pinning.at(x, y) == before.pinning.at(x - 5, y - 2));
        }
}

TEST_CASE("rows_whose_sources_hold_no_water_are_left_unwarped_with_the_bits_of_the_warp")
{
    // Which rows of the result read a wet row: shifted down by 0.75, row y reads rows
    // floor(y - 0.75) and the one below.
    const sim::Carry shift = translation(16, 24, 0.f, 0.75f);
    const sim::Sampler sampler(shift.dx, shift.dy, shift.fresh);
    std::vector<std::uint8_t> wet(24, 0);
    wet[10] = 1;
    const std::vector<std::uint8_t> reads = sim::sources_wet(sampler, wet);
    for (int y = 0; y < 24; ++y)
        CHECK_MESSAGE(bool(reads[size_t(y)]) == (y == 10 || y == 11), "row " << y);
    // A disc in the middle (rows above and below it dry), and water in forms the water's
    // own planes hardly show: distributions that cancel at a site with no density, and
    // evaporation where the water left. The carry skips the dry rows' water; every plane
    // must still be its warp, bit for bit.
    sim::Simulation sim = wet_disc(64, 72);
    sim::State& st = sim.mutable_state();
    st.f[1].at(20, 4) = 0.01f, st.f[3].at(20, 4) = -0.01f;
    st.evaporated.at(40, 66) = 0.002f;
    std::vector<std::pair<std::string, image::Plane>> before;
    for (int i = 0; i < sim::d2q9::q; ++i)
        before.push_back({std::string(1, 'f') + char('0' + i), st.f[size_t(i)]});
    before.push_back({"ux", st.ux});
    before.push_back({"evaporated", st.evaporated});
    before.push_back({"rho_prev", st.rho_prev});
    const sim::Carry carry = sheared(64, 72, 1.5f, 0.75f);
    sim::carry_state(st, carry, {});
    const sim::Sampler s(carry.dx, carry.dy, carry.fresh);
    auto carried = [&](const std::string& name) -> const image::Plane& {
        if (name == "ux")
            return st.ux;
        if (name == "evaporated")
            return st.evaporated;
        if (name == "rho_prev")
            return st.rho_prev;
        return st.f[size_t(std::stoi(name.substr(1)))];
    };
    for (const auto& [name, plane] : before) {
        image::Plane expected(64, 72);
        sim::warp(plane, expected, s, 0.f);
        CHECK_MESSAGE(same_bits(carried(name), expected), name);
    }
    CHECK(st.f[1].at(21, 5) != 0.f);  // (the stray distributions went along)
}

TEST_CASE("rows_that_read_only_zeros_of_a_sparse_plane_are_left_unwarped_with_the_bits_of_the_warp")
{
    // The ink fixed in a disc, a stray grain of it far off, -0 and a denormal elsewhere
    // (zero rows must give the warp's +0; a denormal is not 0), and the fixture and the
    // coverage moved by a fractional shift: each plane the carry skips rows of must
    // still be its warp, bit for bit, and the zero rows must be found.
    sim::Simulation sim = wet_disc(64, 72);
    sim::State& st = sim.mutable_state();
    st.px[0].at(7, 3) = 0.004f;
    st.px[1].at(50, 60) = -0.f;
    st.px[2].at(30, 66) = 1e-40f;
    st.carried->coverage.at(12, 20) = 1.f;
    const std::vector<std::uint8_t> nonzero = sim::nonzero_rows(st.px[1]);
    CHECK(std::count(nonzero.begin(), nonzero.end(), 1) < 40);  // (the disc's rows only)
    CHECK(nonzero[60] == 0);
    CHECK(sim::nonzero_rows(st.px[2])[66] == 1);
    std::vector<std::pair<std::string, image::Plane>> before;
    for (int k = 0; k < 3; ++k)
        before.push_back({"px" + std::to_string(k), st.px[size_t(k)]});
    before.push_back({"h", st.h});
    before.push_back({"coverage", st.carried->coverage});
    const sim::Carry carry = sheared(64, 72, -2.25f, 0.75f);
    sim::carry_state(st, carry, {});
    const sim::Sampler s(carry.dx, carry.dy, carry.fresh);
    for (const auto& [name, plane] : before) {
        image::Plane expected(64, 72);
        sim::warp(plane, expected, s, 0.f);
        const image::Plane& carried = name == "h" ? st.h : name == "coverage" ? st.carried->coverage
                                                                              : st.px[size_t(name[2] - '0')];
        CHECK_MESSAGE(same_bits(carried, expected), name);
    }
    CHECK(st.px[0].at(5, 3) != 0.f);  // (the stray grain went along)
    CHECK(st.px[2].at(28, 66) != 0.f);
}

TEST_CASE("a_palettes_dried_washes_and_their_marks_go_with_the_ink")
{
    // A palette's wash dried (its marks set), carried by a whole number of sites: the
    // layer under and the marks land where the ink did, not where the screen had them.
    sim::InkParams p = default_params();
    p.epsilon_s = 0.02f;  // (dries within the scene)
    auto palette = std::make_shared<sim::Palette>();
    palette->pigments.push_back(*sim::find_pigment("french-ultramarine"));
    palette->pigments.push_back(*sim::find_pigment("burnt-umber"));
    p.palette = palette;
    const sim::Channels channels{2};
    sim::Simulation sim(48, 40, p, channels);
    textured_paper(sim);
    sim.deposit(disc_stamp_with(channels, 48, 40, 20, 20, 6, 1.f));
    for (int i = 0; i < 150; ++i)
        sim.step();
    sim.mutable_state().carry_along();
    const sim::State before = sim.state();
    double marks = 0;
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 48; ++x)
            marks += before.dried.at(x, y);
    REQUIRE(marks > 20);  // (the wash has dried: the test means something)
    sim::carry_state(sim.mutable_state(), translation(48, 40, 5.f, 2.f), {});
    const sim::State& after = sim.state();
    for (int y = 2; y < 40; ++y)
        for (int x = 5; x < 48; ++x) {
            REQUIRE(after.dried.at(x, y) == before.dried.at(x - 5, y - 2));
            REQUIRE(after.px[0].at(x, y) == before.px[0].at(x - 5, y - 2));
            REQUIRE(after.under[1].at(x, y) == before.under[1].at(x - 5, y - 2));
        }
}

TEST_CASE("a_fractional_translation_conserves_water_and_every_pigment")
{
    sim::Simulation sim = wet_disc(64, 56);
    const sim::State& st = sim.state();
    const double water = sum(st.s) + sum(st.rho);
    std::vector<double> pigment;
    for (int k = 0; k < st.channels.count(); ++k)
        pigment.push_back(amount(st, k));
    for (int frame = 0; frame < 5; ++frame) // the disc stays well inside the canvas
        sim::carry_state(sim.mutable_state(), translation(64, 56, 1.37f, -0.61f), {});
    // The weights of a uniform bilinear shift sum to one for every source site: exact
    // in arithmetic; float rounds each product (measured ~1e-7 relative).
    CHECK(std::fabs(sum(st.s) + sum(st.rho) - water) / water < 1e-5);
    for (int k = 0; k < st.channels.count(); ++k)
        CHECK(std::fabs(amount(st, k) - pigment[size_t(k)]) / pigment[size_t(k)] < 1e-5);
    // and it moved: the centre of the water is 5 x (1.37, -0.61) further.
    double mx = 0, m = 0;
    for (int y = 0; y < 56; ++y)
        for (int x = 0; x < 64; ++x) {
            mx += x * double(st.s.at(x, y) + st.rho.at(x, y));
            m += st.s.at(x, y) + st.rho.at(x, y);
        }
    CHECK(mx / m == doctest::Approx(32 + 5 * 1.37).epsilon(0.01));
}

TEST_CASE("a_pan_of_a_fraction_of_a_site_moves_the_state_by_whole_sites_and_keeps_the_rest_as_its_lag")
{
    const int w = 48, h = 40;
    sim::Simulation sim = wet_disc(w, h);
    const sim::State before = sim.state();
    // 0.37 a frame, three frames: 0 whole sites (lag 0.37), then 1 (lag -0.26), then 0
    // (lag 0.11); the screen shows the content moved 1.11, the state holds it moved 1.
    for (int frame = 0; frame < 3; ++frame)
        sim::carry_state(sim.mutable_state(), translation(w, h, 0.37f, 0.f), sim::CarryRules{});
    const sim::State& st = sim.state();
    CHECK(st.carried->lag[0] == doctest::Approx(0.11).epsilon(1e-5));
    CHECK(st.carried->lag[1] == 0.0);
    bool exact = true;  // the water and the fixture moved by one site, bit for bit
    float most_off = 0.f;  // a concentration, to the rounding of amount / water
    for (int y = 0; y < h; ++y)
        for (int x = 1; x < w; ++x) {
            exact &= st.rho.at(x, y) == before.rho.at(x - 1, y) && st.s.at(x, y) == before.s.at(x - 1, y);
            for (size_t c = 0; c < st.pf.size(); ++c) {
                exact &= st.px[c].at(x, y) == before.px[c].at(x - 1, y);
                most_off = std::max(most_off, std::fabs(st.pf[c].at(x, y) - before.pf[c].at(x - 1, y)));
            }
        }
    CHECK(exact);
    CHECK(most_off < 1e-6f);
    for (int k = 0; k < int(st.pf.size()); ++k)
        CHECK(amount(st, k) == doctest::Approx(amount(before, k)).epsilon(1e-6));  // nothing lost, nothing made
    // Any carry that is no translation takes the lag back into its offsets.
    sim::Carry zoom = translation(w, h, 0.f, 0.f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            zoom.dx.at(x, y) = (x - w / 2.f) * -0.01f;
    sim::carry_state(sim.mutable_state(), zoom, sim::CarryRules{});
    CHECK(st.carried->lag[0] == 0.0);
}

TEST_CASE("a_carry_given_its_sampler_moves_the_state_as_one_that_makes_its_own")
{
    // carry_between hands the carry the sampler its check made (motion_vectors_test:
    // the same sampler); the carry then takes it instead of making one, and the carry's
    // vectors instead of copying them.
    sim::Simulation given = wet_disc(48, 40), made = wet_disc(48, 40);
    sim::Carry carry = translation(48, 40, 2.6f, -1.3f);
    for (int y = 10; y < 20; ++y)
        for (int x = 8; x < 18; ++x)
            carry.fresh.at(x, y) = 1;
    auto sampler = std::make_shared<sim::Sampler>(carry.dx, carry.dy, image::MaskPlane());
    sampler->leave_fresh(carry.fresh);
    sim::Carry with = carry;
    with.sampler = sampler;
    sim::carry_state(given.mutable_state(), std::move(with), {});
    sim::carry_state(made.mutable_state(), carry, {});
    std::vector<std::string> differ;
    sim::for_each_plane(given.state(), [&](const std::string& name, const image::Plane& p) {
        sim::for_each_plane(made.state(), [&](const std::string& other, const image::Plane& q) {
            if (name == other && !same_bits(p, q))
                differ.push_back(name);
        });
    });
    CHECK_MESSAGE(differ.empty(), (differ.empty() ? std::string() : differ[0]));
    CHECK(given.state().carried->moved_x.at(5, 5) == -2.6f); // the vectors, taken
}

TEST_CASE("fresh_sites_are_dry_clean_paper")
{
    sim::Simulation sim = wet_disc(48, 40);
    sim::Carry c = translation(48, 40, 0.5f, 0.f);
    for (int y = 10; y < 30; ++y)
        for (int x = 15; x < 35; ++x)
            c.fresh.at(x, y) = 1;
    sim::carry_state(sim.mutable_state(), c, {});
    const sim::State& st = sim.state();
    for (int y = 10; y < 30; ++y)
        for (int x = 15; x < 35; ++x) {
            REQUIRE(st.s.at(x, y) == 0.f);
            REQUIRE(st.rho.at(x, y) == 0.f);
            REQUIRE(st.px[0].at(x, y) == 0.f);
            REQUIRE(st.h.at(x, y) == 0.f);
            REQUIRE(st.carried->coverage.at(x, y) == 0.f);
            REQUIRE(st.rho_trim.at(x, y) == sim::kNeverWet);
        }
    CHECK(st.s.at(24 - 9, 20) + st.rho.at(24 - 9, 20) == 0.f);
}

TEST_CASE("paper_on_the_screen_stays_while_the_ink_moves")
{
    sim::Simulation sim = wet_disc(48, 40);
    const sim::State before = sim.state();
    sim::CarryRules screen;
    screen.paper = sim::PaperFollow::screen;
    sim::carry_state(sim.mutable_state(), translation(48, 40, 4.f, 0.f), screen);
    CHECK(same_bits(sim.state().grain, before.grain));
    CHECK(sim.state().s.at(30, 20) == before.s.at(26, 20));
}

TEST_CASE("paper_stretched_too_far_fades_into_fresh_paper_over_the_regeneration_frames_and_moved_paper_does_not")
{
    const int w = 48, h = 40;
    sim::Simulation sim = wet_disc(w, h);
    sim::CarryRules rules;  // stretch 0.5, over 8 frames
    sim::carry_state(sim.mutable_state(), translation(w, h, 2.5f, 1.f), rules);
    CHECK(count_above(sim.state().carried->fade, 0.f) == 0);
    // A zoom by 1.8 about the centre: the paper stretched by 0.8.
    sim::Carry zoom = translation(w, h, 0.f, 0.f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            zoom.dx.at(x, y) = (x - w / 2.f) / 1.8f - (x - w / 2.f);
            zoom.dy.at(x, y) = (y - h / 2.f) / 1.8f - (y - h / 2.f);
        }
    sim::carry_state(sim.mutable_state(), zoom, rules);
    const sim::Carried& c = *sim.state().carried;
    CHECK(c.fade.at(24, 20) == doctest::Approx(1.f / 8));  // it starts to fade in: no pop
    const float grain = sim.state().grain.at(24, 20);
    for (int frame = 2; frame <= 7; ++frame) {
        sim::Carry tiny = translation(w, h, 1.f, 0.f);  // (a still carry is skipped)
        sim::carry_state(sim.mutable_state(), tiny, rules);
        CHECK(c.fade.at(24 + frame - 1, 20) == doctest::Approx(frame / 8.f));
    }
    sim::carry_state(sim.mutable_state(), translation(w, h, 1.f, 0.f), rules);
    CHECK(c.fade.at(24 + 7, 20) == 0.f);  // all there: it is the paper now
    CHECK(sim.state().grain.at(24 + 7, 20) != grain);
}
