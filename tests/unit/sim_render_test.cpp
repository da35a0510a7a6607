// Phase 9, the look of the paper: render() against its formula, site by site.

#include "sim/render.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cstdint>

using namespace inkplay;

namespace {

/// Values in [-0.5, 1.5): negative and above-one sums, and exact zeros of alpha.
float pattern(int x, int y, int plane)
{
    const unsigned h = unsigned(x) * 73856093u ^ unsigned(y) * 19349663u ^ unsigned(plane + 1) * 83492791u;
    return h % 5 == 0 ? 0.f : float(h % 20000) / 10000.f - 0.5f;
}

}  // namespace

TEST_CASE("render_gives_each_site_the_colour_of_its_formula")
{
    // 37 sites a row: not a multiple of any vector width, so remainders are covered.
    for (int pigments : {1, 3}) {
        for (bool trimming : {false, true}) {
            CAPTURE(pigments);
            CAPTURE(trimming);
            sim::State st(37, 9, sim::Channels{pigments});
            int plane = 0;
            for (auto* set : {&st.px, &st.pf})
                for (auto& p : *set)
                    for (int y = 0; y < 9; ++y)
                        for (int x = 0; x < 37; ++x)
                            p.at(x, y) = pattern(x, y, plane++ % 97);
            for (int y = 0; y < 9; ++y)
                for (int x = 0; x < 37; ++x) {
                    st.rho_trim.at(x, y) = pattern(x, y, 200) - 0.4f;
                    st.grain.at(x, y) = pattern(x, y, 201);
                }
            sim::InkParams params;
            params.boundary_trimming = trimming;
            params.trim_scale = 0.3f;
            params.trim_bias = -0.2f;
            const sim::Rendered out = sim::render(st, params);
            int differ = 0;
            for (int y = 0; y < 9; ++y)
                for (int x = 0; x < 37; ++x) {
                    // The formula (render.h): bare paper where trimmed, else 1 - C/A.
                    float want[4];
                    const bool bare = trimming
                                      && st.rho_trim.at(x, y) + params.trim_scale * (st.grain.at(x, y) + params.trim_bias)
                                             < 0.f;
                    const int alpha = st.channels.alpha();
                    const float a = std::clamp(st.px[alpha].at(x, y) + st.pf[alpha].at(x, y), 0.f, 1.f);
                    for (int c = 0; c < 3; ++c) {
                        const float ink = c < pigments ? std::clamp(st.px[c].at(x, y) + st.pf[c].at(x, y), 0.f, 1.f)
                                                       : 0.f;
                        want[c] = bare ? 1.f : a > 0.f ? 1.f - std::min(ink / a, 1.f) : 1.f;
                    }
                    want[3] = bare ? 0.f : a;
                    for (int c = 0; c < 4; ++c)
                        if (std::bit_cast<std::uint32_t>(out.rgba[c].at(x, y)) != std::bit_cast<std::uint32_t>(want[c])
                            && differ++ < 3)
                            MESSAGE("(", x, ", ", y, ") channel ", c, ": ", out.rgba[c].at(x, y), " vs ", want[c]);
                }
            CHECK(differ == 0);
        }
    }
}
