// The band the boundary's evaporation acts on (sim/step/edge_band.h): its weight
// along an edge is the outermost site's exposure, whatever the width; it reaches
// inwards over the band and no further; it is isotropic; a closed canvas's edge is a
// wall, not dry paper.

#include "sim/step/edge_band.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace inkplay;

namespace {

/// dry_share of a state whose rho is 1 where `wet` says so, 0 elsewhere.
template <typename Wet> image::Plane dry_share(int w, int h, float sigma, Wet&& wet)
{
    sim::State st(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            st.rho.at(x, y) = wet(x, y) ? 1.f : 0.f;
    image::Plane band(w, h);
    const sim::EdgeBandKernel kernel = sim::edge_band_kernel(sigma);
    for (int y0 = 0; y0 < h; y0 += 8)  // in tiles, as the step runs it
        for (int x0 = 0; x0 < w; x0 += 32)
            sim::edge_band(st, st.rho, kernel, band, sim::Tile{x0, std::min(w, x0 + 32), y0, std::min(h, y0 + 8)});
    return band;
}

}  // namespace

TEST_CASE("along a straight edge the band sums to the outermost site's exposure, and reaches no further than it should")
{
    for (float sigma : {0.5f, 1.f, 2.5f, 4.f}) {
        const int w = 64, h = 48, edge = 20;  // dry columns x < edge
        const image::Plane band = dry_share(w, h, sigma, [&](int x, int) { return x >= edge; });
        const int reach = sim::edge_band_kernel(sigma).radius;
        double along = 0;
        for (int x = edge; x < w; ++x)
            along += band.at(x, h / 2);
        CHECK(along == doctest::Approx(sim::exposure(1, 2)).epsilon(1e-5));  // (0.3: one axial, two diagonal sides)
        CHECK(band.at(edge + reach, h / 2) == 0.f);         // no further in than the band
        CHECK(band.at(edge + reach - 1, h / 2) > 0.f);
        for (int x = edge + 1; x < edge + reach; ++x)       // falling inwards
            CHECK(band.at(x, h / 2) < band.at(x - 1, h / 2));
        // the canvas's own edges (top, bottom, right) are walls: no share there
        CHECK(band.at(w - 1, 0) == 0.f);
        CHECK(band.at(w - 1, h - 1) == 0.f);
    }
}

TEST_CASE("the band is isotropic: a round stain's dry share is the same at the same distance in every direction")
{
    const int n = 81;
    const float c = 40.f, r = 12.f;
    const image::Plane band = dry_share(n, n, 2.5f, [&](int x, int y) { return std::hypot(x - c, y - c) > r; });
    // sites at distance ~r - 2 from the centre, axial against diagonal directions
    double axial = 0, diagonal = 0;
    const float d = r - 2.f;
    axial = band.at(int(c + d), int(c)) + band.at(int(c), int(c + d)) + band.at(int(c - d), int(c)) + band.at(int(c), int(c - d));
    const int k = int(std::lround(d / std::sqrt(2.f)));
    diagonal = band.at(int(c) + k, int(c) + k) + band.at(int(c) - k, int(c) + k) + band.at(int(c) + k, int(c) - k)
               + band.at(int(c) - k, int(c) - k);
    MESSAGE("dry share at distance " << d << ": axial " << axial / 4 << ", diagonal " << diagonal / 4);
    CHECK(axial > 0);
    CHECK(diagonal == doctest::Approx(axial).epsilon(0.15));  // (the diagonal sites are at a distance rounded to the lattice)
    // and the whole ring is symmetric under the lattice's own mirrors: to the bit
    // across an axis (the taps are summed in mirrored pairs), to the rounding of the
    // sums across the diagonal (rows are summed first)
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            REQUIRE(band.at(x, y) == band.at(n - 1 - x, y));
            REQUIRE(band.at(x, y) == band.at(x, n - 1 - y));
            REQUIRE(band.at(x, y) == doctest::Approx(band.at(y, x)).epsilon(1e-5));
        }
}

TEST_CASE("a wet sheet has no dry share; a dry site's own dryness is not one of its sides")
{
    const image::Plane wet = dry_share(40, 30, 2.5f, [](int, int) { return true; });
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x)
            REQUIRE(wet.at(x, y) == 0.f);
    // one dry site in a wet sheet: its neighbours see it, it does not see itself
    const image::Plane one = dry_share(41, 41, 1.f, [](int x, int y) { return !(x == 20 && y == 20); });
    CHECK(one.at(20, 20) == 0.f);
    CHECK(one.at(21, 20) > 0.f);
    CHECK(one.at(21, 20) > one.at(21, 21));
}
