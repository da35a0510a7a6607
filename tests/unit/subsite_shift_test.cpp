// A plane shifted by a fraction of a pixel (image/subsite_shift.h): a whole shift
// copies, a ramp comes back exact, no sample leaves the range of the two pixels it
// falls between, and it keeps more fine detail than bilinear.

#include "image/subsite_shift.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace inkplay;

namespace {

image::Plane checker(int w, int h)
{
    image::Plane p(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            p.at(x, y) = 0.5f + 0.4f * std::sin(1.9f * x) * std::cos(1.3f * y);  // detail near Nyquist
    return p;
}

}  // namespace

TEST_CASE("a_whole_shift_copies_and_a_ramp_is_shifted_exactly")
{
    image::Plane a = checker(40, 30), copy = a;
    image::shift_by_fraction({&a}, 2.0, -1.0);
    for (int y = 0; y < 29; ++y)
        for (int x = 0; x < 38; ++x)
            REQUIRE(a.at(x, y + 1) == copy.at(x + 2, y));
    image::Plane ramp(40, 30);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x)
            ramp.at(x, y) = 0.25f * x + 0.5f * y;
    image::shift_by_fraction({&ramp}, 0.3, -0.45);
    for (int y = 2; y < 28; ++y)
        for (int x = 2; x < 37; ++x)
            REQUIRE(ramp.at(x, y) == doctest::Approx(0.25 * (x + 0.3) + 0.5 * (y - 0.45)).epsilon(1e-5));
}

TEST_CASE("a_shifted_sample_stays_between_the_two_pixels_it_falls_between_and_keeps_more_detail_than_bilinear")
{
    const image::Plane before = checker(64, 48);
    for (const double t : {0.2, 0.37, 0.5}) {
        image::Plane a = before;
        image::shift_by_fraction({&a}, t, 0.0);
        double kept = 0, bilinear = 0, energy = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 1; x < 62; ++x) {
                const float lo = std::min(before.at(x, y), before.at(x + 1, y));
                const float hi = std::max(before.at(x, y), before.at(x + 1, y));
                REQUIRE(a.at(x, y) >= lo);
                REQUIRE(a.at(x, y) <= hi);
                const double mean = 0.5;
                const double linear = (1 - t) * before.at(x, y) + t * before.at(x + 1, y);
                energy += std::pow(before.at(x, y) - mean, 2);
                kept += std::pow(a.at(x, y) - mean, 2);
                bilinear += std::pow(linear - mean, 2);
            }
        CAPTURE(t);
        CHECK(kept > bilinear * 1.05);
        CHECK(kept < energy * 1.001);
    }
}
