// Moving shots (docs/model.md "Moving shots"): the backward warp, carrying a state
// along a motion field, and temporal follow's deposit.

#include "common/error.h"
#include "sim/follow/carry.h"
#include "sim/pigment/palette_fit.h"
#include "sim/pigment/pigments.h"
#include "sim/follow/warp.h"
#include "sim_helpers.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <set>

using namespace inkplay;
using namespace inkplay::test;

namespace {

/// A plane of values that differ at every site (no symmetry hides a wrong index).
image::Plane ramp_plane(int w, int h)
{
    image::Plane p(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            p.at(x, y) = 0.25f + 0.01f * x + 0.003f * y * y + 0.1f * std::sin(0.7f * x * y);
    return p;
}

/// A carry that moves everything by (move_x, move_y) sites from one frame to the next.
sim::Carry translation(int w, int h, float move_x, float move_y)
{
    sim::Carry c;
    c.dx = image::Plane(w, h);
    c.dy = image::Plane(w, h);
    c.dx.fill(0.f - move_x); // site (x, y) was at (x - move_x, y - move_y) (and 0 is +0)
    c.dy.fill(0.f - move_y);
    c.fresh = image::MaskPlane(w, h);
    return c;
}

/// translation() with a slight shear (a fiftieth of a site across the canvas per site):
/// no longer one translation, so the carry stays a bilinear warp (follow/lag.h).
sim::Carry sheared(int w, int h, float move_x, float move_y)
{
    sim::Carry c = translation(w, h, move_x, move_y);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            c.dx.at(x, y) += 0.002f * float(y - h / 2);
    return c;
}

/// A wet, partly settled disc on the default paper, carried along.
sim::Simulation wet_disc(int w, int h, int steps = 40)
{
    sim::Simulation sim(w, h, default_params());
    textured_paper(sim);
    sim.deposit(disc_stamp(w, h, w / 2.f, h / 2.f, 9, 2.f));
    for (int i = 0; i < steps; ++i)
        sim.step();
    sim.mutable_state().carry_along();
    return sim;
}

/// Every amount of constituent k on the paper: surface, flow and fixed.
double amount(const sim::State& st, int k)
{
    double total = 0;
    for (int y = 0; y < st.height(); ++y)
        for (int x = 0; x < st.width(); ++x)
            total += double(st.ps[k].at(x, y)) * st.s.at(x, y) + double(st.pf[k].at(x, y)) * st.rho.at(x, y) +
                     st.px[k].at(x, y);
    return total;
}

bool same_bits(const image::Plane& a, const image::Plane& b)
{
    for (int y = 0; y < a.height(); ++y)
        if (std::memcmp(a.row(y), b.row(y), sizeof(float) * size_t(a.width())) != 0)
            return false;
    return true;
}

} // namespace

TEST_CASE("a_zero_offset_warp_gives_every_value_back_bit_for_bit")
{
    const image::Plane src = ramp_plane(37, 23);
    const sim::Carry still = translation(37, 23, 0.f, 0.f);
    const sim::Sampler s(still.dx, still.dy, still.fresh);
    image::Plane dst(37, 23);
    sim::warp(src, dst, s, -1.f);
    CHECK(same_bits(src, dst));
}

namespace {

/// Warps two planes and three amounts by `s` together and counts the sites whose value
/// is not exactly the bilinear mix of the four values its sampler names, as a + f (b -
/// a) (for an amount, of the amounts per unit of water, divided by the water after).
int sites_off_their_taps(const sim::Sampler& s, int w, int h)
{
    // (three amounts by the same water: warped together, the water read once for them;
    // somewhere the water after is 0)
    const image::Plane src = ramp_plane(w, h), water = ramp_plane(w, h);
    image::Plane water_after = ramp_plane(w, h);
    for (int x = 0; x < w; x += 7)
        water_after.at(x, h / 2) = 0.f;
    std::vector<image::Plane> sources, amounts;
    for (int k = 0; k < 3; ++k) {
        sources.push_back(ramp_plane(w, h));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                sources[k].at(x, y) *= 1.f + 0.37f * k;
        amounts.emplace_back(w, h);
    }
    // (and two planes, with fresh values of their own: warped together too)
    image::Plane plain(w, h), plain2(w, h);
    std::vector<sim::WarpJob> jobs = {sim::WarpJob{&src, &plain, -3.f}, sim::WarpJob{&sources[1], &plain2, 7.f}};
    for (int k = 0; k < 3; ++k)
        jobs.push_back(sim::WarpJob{&sources[k], &amounts[k], 0.f, &water, &water_after});
    sim::warp(jobs, s);
    auto value = [&](const image::Plane& from, int x, int y, bool per_water) {
        const std::int32_t i = s.at.at(x, y);
        const int right = s.next.at(x, y) & 1, down = (s.next.at(x, y) >> 1) & 1;
        auto v = [&](int dx_, int dy_) {
            const int sx = i % int(from.stride()) + dx_, sy = i / int(from.stride()) + dy_;
            return per_water ? from.at(sx, sy) * water.at(sx, sy) : from.at(sx, sy);
        };
        const float a = v(0, 0), b = v(right, 0), c = v(0, down), d = v(right, down);
        const float fx = s.fx.at(x, y), fy = s.fy.at(x, y);
        const float top = a + fx * (b - a), bottom = c + fx * (d - c);
        return top + fy * (bottom - top);
    };
    int wrong = 0, read = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (s.at.at(x, y) < 0) {
                wrong += plain.at(x, y) != -3.f;
                wrong += plain2.at(x, y) != 7.f;
                continue;
            }
            ++read;
            const float p = value(src, x, y, false), p2 = value(sources[1], x, y, false);
            wrong += std::memcmp(&plain.at(x, y), &p, sizeof(float)) != 0;
            wrong += std::memcmp(&plain2.at(x, y), &p2, sizeof(float)) != 0;
            for (int k = 0; k < 3; ++k) {
                const float after = water_after.at(x, y);
                const float expected = after > 0.f ? value(sources[k], x, y, true) / after : 0.f;
                wrong += std::memcmp(&amounts[k].at(x, y), &expected, sizeof(float)) != 0;
            }
        }
    CHECK(read > w * h / 2);
    return wrong;
}

/// The vectors of a camera turning (by the angle whose cosine and sine are `cos_a`,
/// `sin_a`) and zooming by `zoom` about the centre, panning by (2.3, -0.4).
std::pair<sim::Plane, sim::Plane> turning_zooming(int w, int h, float cos_a, float sin_a, float zoom)
{
    sim::Plane dx(w, h), dy(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float cx = x - w / 2.f, cy = y - h / 2.f;
            dx.at(x, y) = zoom * (cos_a * cx - sin_a * cy) - cx - 2.3f;
            dy.at(x, y) = zoom * (sin_a * cx + cos_a * cy) - cy + 0.4f;
        }
    return {std::move(dx), std::move(dy)};
}

/// The lengths of a sampler's contiguous runs (-1 for any other run).
std::set<int> run_lengths(const sim::Sampler& s)
{
    std::set<int> lengths;
    for (const sim::Sampler::Run& run : s.runs)
        lengths.insert(run.contiguous ? run.x1 - run.x0 : -1);
    return lengths;
}

} // namespace

TEST_CASE("a_turning_zooming_warp_gives_at_every_site_the_bilinear_value_of_its_own_taps")
{
    // A camera turning and zooming: rows break into runs of every length (the vector
    // runs, their overlapping last vectors, runs shorter than a vector, gathered sites),
    // and each site must still get exactly the bilinear mix of the four values its
    // sampler names, for a plane and for an amount per unit of water.
    const int w = 203, h = 61;
    const auto [dx, dy] = turning_zooming(w, h, 0.998f, 0.061f, 1.031f);
    const sim::Sampler s(dx, dy, image::MaskPlane());
    const std::set<int> lengths = run_lengths(s);
    REQUIRE(lengths.count(-1) == 1); // some gathered
    REQUIRE(std::count_if(lengths.begin(), lengths.end(), [](int n) { return n > 16 && n % 16 != 0; }) > 3);
    REQUIRE(std::count_if(lengths.begin(), lengths.end(), [](int n) { return n > 0 && n < 16; }) > 3);
    CHECK(sites_off_their_taps(s, w, h) == 0);
}

TEST_CASE("a_slowly_turning_warps_long_runs_give_every_site_the_bilinear_value_of_its_own_taps")
{
    // Runs of many vectors (a slow turn and zoom): each run's vectors, then its last one
    // overlapping the one before, must give every site the same bits as its own taps.
    const int w = 397, h = 45;
    const auto [dx, dy] = turning_zooming(w, h, 1.f, 0.004f, 1.002f);
    const sim::Sampler s(dx, dy, image::MaskPlane());
    const std::set<int> lengths = run_lengths(s);
    REQUIRE(std::count_if(lengths.begin(), lengths.end(), [](int n) { return n >= 64 && n % 16 != 0; }) > 3);
    CHECK(sites_off_their_taps(s, w, h) == 0);
}

TEST_CASE("a_samplers_runs_split_each_row_as_a_site_by_site_scan_does")
{
    // The runs' definition, site by site: a contiguous run goes on while each site
    // reads its pair of sources, each the one after its left neighbour's; any other run
    // until a site that could begin a contiguous run of two. The sampler finds the same
    // runs from flags and memchr: for a turning, zooming camera, for jittered vectors
    // (runs of one and two), and with fresh sites left out afterwards (the rows redone).
    const int w = 203, h = 61;
    auto scan = [&](const sim::Sampler& s) {
        std::vector<sim::Sampler::Run> runs;
        for (int y = 0; y < h; ++y) {
            const std::int32_t* a = s.at.row(y);
            const std::uint8_t* n = s.next.row(y);
            auto pair = [&](int x) { return a[x] >= 0 && (n[x] & 3) == 3; };
            for (int x = 0, end = 0; x < w; x = end) {
                const bool contiguous = pair(x);
                for (end = x + 1; end < w; ++end)
                    if (contiguous ? !(a[end] == a[end - 1] + 1 && pair(end))
                                   : pair(end) && end + 1 < w && a[end + 1] == a[end] + 1)
                        break;
                runs.push_back({x, end, a[x] - x, contiguous});
            }
        }
        return runs;
    };
    auto same = [](const std::vector<sim::Sampler::Run>& a, const std::vector<sim::Sampler::Run>& b) {
        return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const auto& p, const auto& q) {
                   return p.x0 == q.x0 && p.x1 == q.x1 && p.base == q.base && p.contiguous == q.contiguous;
               });
    };
    sim::Plane dx(w, h), dy(w, h), jx(w, h), jy(w, h);
    image::MaskPlane fresh(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float cx = x - w / 2.f, cy = y - h / 2.f;
            dx.at(x, y) = 1.031f * (0.998f * cx - 0.061f * cy) - cx - 2.3f;
            dy.at(x, y) = 1.031f * (0.061f * cx + 0.998f * cy) - cy + 0.4f;
            jx.at(x, y) = 0.6f * std::sin(1.7f * x + 0.3f * y); // (rounds to -1, 0 or 1 site)
            jy.at(x, y) = 0.6f * std::cos(0.9f * x * y);
            fresh.at(x, y) = std::uint8_t((x * 7 + y * 3) % 23 == 0 || (y > 40 && x > 150));
        }
    sim::Sampler turning(dx, dy, image::MaskPlane()), jittered(jx, jy, image::MaskPlane());
    CHECK(same(turning.runs, scan(turning)));
    CHECK(same(jittered.runs, scan(jittered)));
    const size_t before = turning.runs.size();
    turning.leave_fresh(fresh);
    jittered.leave_fresh(fresh);
    CHECK(turning.runs.size() > before); // (the fresh sites cut runs)
    CHECK(same(turning.runs, scan(turning)));
    CHECK(same(jittered.runs, scan(jittered)));
}

TEST_CASE("an_integer_translation_moves_each_value_by_that_many_sites_and_the_way_in_is_fresh")
{
    const image::Plane src = ramp_plane(40, 30);
    const sim::Carry move = translation(40, 30, 3.f, -2.f); // right 3, up 2
    const sim::Sampler s(move.dx, move.dy, move.fresh);
    image::Plane dst(40, 30);
    sim::warp(src, dst, s, -7.f);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
            const int from_x = x - 3, from_y = y + 2;
            if (from_x < 0 || from_y >= 30)
                CHECK(dst.at(x, y) == -7.f); // came from outside the frame
            else
                CHECK(dst.at(x, y) == src.at(from_x, from_y));
        }
}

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

TEST_CASE("a_warp_that_skips_zero_rows_refuses_a_fresh_value_its_fill_would_not_give")
{
    const image::Plane src = ramp_plane(20, 12);
    const sim::Carry move = translation(20, 12, 0.f, 3.f);
    const sim::Sampler s(move.dx, move.dy, move.fresh);
    const std::vector<std::uint8_t> reads(12, 1);
    image::Plane dst(20, 12);
    CHECK_THROWS_AS(sim::warp({sim::WarpJob{&src, &dst, -1.f, nullptr, nullptr, &reads}}, s), inkplay::Error);
    CHECK_NOTHROW(sim::warp({sim::WarpJob{&src, &dst, 0.f, nullptr, nullptr, &reads}}, s));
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
