// Colour: the shipped OCIO config, file rules, reference values, round trips.

#include "color/color_pipeline.h"
#include "common/error.h"

#include <doctest/doctest.h>

#include <cstdlib>

using namespace inkplay;

namespace {
const std::string shipped = INKPLAY_SOURCE_DIR "/ocio/config.ocio";

std::array<sim::Plane, 3> grey(float v)
{
    std::array<sim::Plane, 3> rgb;
    for (auto& p : rgb) {
        p.reset(3, 2);
        p.fill(v);
    }
    return rgb;
}
}  // namespace

TEST_CASE("config_resolution_prefers_the_flag_then_the_environment")
{
    ::setenv("OCIO", "/from/env.ocio", 1);
    CHECK(color::resolve_config_path("/flag.ocio", shipped) == "/flag.ocio");
    CHECK(color::resolve_config_path("", shipped) == "/from/env.ocio");
    ::unsetenv("OCIO");
    CHECK(color::resolve_config_path("", shipped) == shipped);
}

TEST_CASE("file_rules_give_acescg_for_exr_and_srgb_for_tiff")
{
    const color::ColorPipeline colour(shipped);
    CHECK(colour.working_space() == "sRGB - Texture");
    CHECK(colour.space_for("", "shot.1001.exr") == "ACEScg");
    CHECK(colour.space_for("", "SHOT.EXR") == "ACEScg");
    CHECK(colour.space_for("", "stroke_01.tif") == "sRGB - Texture");
    CHECK(colour.space_for("", "stroke_01.tiff") == "sRGB - Texture");
    CHECK(colour.space_for("lin_rec709", "x.exr") == "Linear Rec.709 (sRGB)");
    CHECK_THROWS_AS(colour.space_for("no such space", "x.exr"), Error);
    CHECK(colour.is_data("Raw"));
}

TEST_CASE("acescg_mid_grey_is_the_published_srgb_value_and_round_trips")
{
    const color::ColorPipeline colour(shipped);
    auto rgb = grey(0.18f);
    colour.convert({&rgb[0], &rgb[1], &rgb[2]}, "ACEScg", "sRGB - Texture");
    for (auto& p : rgb)
        CHECK(p.at(2, 1) == doctest::Approx(0.461356).epsilon(1e-5));
    colour.convert({&rgb[0], &rgb[1], &rgb[2]}, "sRGB - Texture", "ACEScg");
    for (auto& p : rgb)
        CHECK(p.at(0, 0) == doctest::Approx(0.18).epsilon(1e-5));
    auto lin = grey(0.18f);
    colour.convert({&lin[0], &lin[1], &lin[2]}, "ACEScg", "Linear Rec.709 (sRGB)");
    CHECK(lin[1].at(1, 1) == doctest::Approx(0.18).epsilon(1e-4));
}

TEST_CASE("data_is_never_converted")
{
    const color::ColorPipeline colour(shipped);
    auto rgb = grey(0.3f);
    colour.convert({&rgb[0], &rgb[1], &rgb[2]}, "Raw", "sRGB - Texture");
    CHECK(rgb[0].at(0, 0) == 0.3f);
}

TEST_CASE("a_broken_config_is_named")
{
    try {
        color::ColorPipeline colour("/nonexistent/config.ocio");
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(e.kind() == ErrorKind::config);
        CHECK(std::string(e.what()).find("/nonexistent/config.ocio") != std::string::npos);
    }
}
