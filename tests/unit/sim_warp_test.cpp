// Moving shots (docs/model.md "Moving shots"): the backward warp and its sampler
// (sim/follow/warp.h), bit for bit against bilinear, its runs and its zero rows.

#include "common/error.h"
#include "sim/follow/warp.h"
#include "carry_helpers.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <set>

using namespace inkplay;
using namespace inkplay::test;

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
