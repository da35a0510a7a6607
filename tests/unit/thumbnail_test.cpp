// The terminal thumbnail of thesis 4.2.3's number keys.

#include "run/thumbnail.h"

#include <doctest/doctest.h>

using namespace inkplay;

TEST_CASE("a_thumbnail_shows_the_map_in_true_colour_with_its_statistics")
{
    sim::State st(40, 20);
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x)
            st.rho.at(x, y) = x < 20 ? 0.f : 1.f;
    const std::string t = app::terminal_thumbnail(sim::aov(st, "water"), 20);
    CHECK(t.rfind("map water: min 0  mean 0.5  max 1\n", 0) == 0);
    CHECK(t.find("\033[38;2;0;0;0m") != std::string::npos);        // the dry half, black
    CHECK(t.find("\033[38;2;255;255;255m") != std::string::npos);  // the wet half, white
    int rows = 0;
    for (char c : t)
        rows += c == '\n';
    CHECK(rows == 1 + 5);  // the stats line, then 20 sites / 2 per cell / (40/20) per column
}

TEST_CASE("velocity_is_shown_by_its_length")
{
    sim::State st(4, 4);
    st.ux.at(1, 1) = 3.f;
    st.uy.at(1, 1) = 4.f;
    const app::MapStats s = app::map_stats(sim::aov(st, "velocity"));
    CHECK(s.max == doctest::Approx(5.0));
    CHECK(s.min == 0.0);
}
