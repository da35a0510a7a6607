// What a frame deposits (thesis 4.3.1, eq. 6): build_stamp() against its rules, site
// by site, for every alpha rule and the optional water and glue layers.

#include "sim/stamp.h"
#include "sim/frame_pixels.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace inkplay;

namespace {

/// Values in [-0.5, 1.5) with exact zeros: out of gamut, transparent, over one.
float pattern(int x, int y, int plane)
{
    const unsigned h = unsigned(x) * 73856093u ^ unsigned(y) * 19349663u ^ unsigned(plane + 1) * 83492791u;
    return h % 5 == 0 ? 0.f : float(h % 20000) / 10000.f - 0.5f;
}

float clamp01(float v) { return std::min(std::max(v, 0.f), 1.f); }
long byte(float v) { return std::lround(clamp01(v) * 255.f); }  // thesis: the masking colour is 8-bit

}  // namespace

TEST_CASE("a_stamp_holds_at_each_site_what_the_alpha_rules_and_amounts_give")
{
    // 37 rows: several bands of rows, the last one short.
    const int w = 29, h = 37;
    sim::FramePixels frame;
    for (int c = 0; c < 3; ++c) {
        frame.rgb[c].reset(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                frame.rgb[c].at(x, y) = pattern(x, y, c);
    }
    // Some sites exactly the masking colour (8-bit 51, 102, 204).
    for (int y = 0; y < h; y += 3)
        for (int x = y % 2; x < w; x += 4) {
            frame.rgb[0].at(x, y) = 0.2f;
            frame.rgb[1].at(x, y) = 0.4f;
            frame.rgb[2].at(x, y) = 0.8f;
        }
    image::Plane alpha(w, h), water(w, h), glue(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            alpha.at(x, y) = pattern(x, y, 3);
            water.at(x, y) = pattern(x, y, 4);
            glue.at(x, y) = pattern(x, y, 5);
        }
    enum Rule { alpha_channel, from_image, masking, none };
    for (Rule rule : {alpha_channel, from_image, masking, none})
        for (bool invert : {false, true})
            for (bool layers : {false, true}) {
                CAPTURE(int(rule));
                CAPTURE(invert);
                CAPTURE(layers);
                sim::FramePixels f = frame;
                if (rule == alpha_channel)
                    f.alpha = alpha;
                if (layers) {
                    f.water = water;
                    f.glue = glue;
                }
                sim::StampRules rules;
                rules.alpha_from_image = rule == from_image;
                if (rule == masking)
                    rules.masking_colour = std::array<int, 3>{51, 102, 204};
                rules.invert_alpha = invert;
                rules.water_amount = 0.75f;
                rules.glue_amount = 0.125f;
                const sim::Stamp stamp = sim::build_stamp(f, rules);
                const sim::Channels ch;
                REQUIRE(int(stamp.conc.size()) == ch.count());
                int wrong = 0, transparent = 0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const float r = f.rgb[0].at(x, y), g = f.rgb[1].at(x, y), b = f.rgb[2].at(x, y);
                        float a = 1.f;
                        if (rule == alpha_channel)
                            a = clamp01(alpha.at(x, y));
                        else if (rule == from_image)
                            a = clamp01(std::max({r, g, b}));
                        else if (rule == masking)
                            a = byte(r) == 51 && byte(g) == 102 && byte(b) == 204 ? 0.f : 1.f;
                        if (invert)
                            a = 1.f - a;
                        transparent += a == 0.f;
                        const float want_water = layers ? std::max(water.at(x, y), 0.f) : a * 0.75f;
                        const float want_glue = layers ? std::max(glue.at(x, y), 0.f) : 0.125f;
                        wrong += stamp.water.at(x, y) != want_water;
                        // The pixel's amounts, C = 1 - R ... (eq. 6) at coverage a and the
                        // alpha pigment a, as concentrations in its water.
                        const float per_water = want_water > 0.f ? a / want_water : 0.f;
                        for (int c = 0; c < 3; ++c)
                            wrong += stamp.conc[c].at(x, y) != clamp01(1.f - f.rgb[c].at(x, y)) * per_water;
                        wrong += stamp.conc[ch.glue()].at(x, y) != want_glue;
                        wrong += stamp.conc[ch.alpha()].at(x, y) != per_water;
                    }
                CHECK(wrong == 0);
                const image::Plane resolved = sim::resolve_alpha(f, rules);
                int differ = 0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)  // where the ink stays, its alpha pigment is the alpha
                        differ += stamp.water.at(x, y) > 0.f && std::fabs(resolved.at(x, y) - stamp.conc[ch.alpha()].at(x, y) * stamp.water.at(x, y))
                                  > 1e-6f * std::max(1.f, resolved.at(x, y));
                CHECK(differ == 0);
                if (rule != none)  // the rule made some sites transparent (or opaque, inverted)
                    CHECK(transparent > 0);
            }
}
