// Renderers' motion vectors (motion/): conventions named by parameters, channels found
// in a file, decoding, inversion, the check that finds what comes into view, the
// camera's part of the motion.

#include "common/error.h"
#include "config/param_set.h"
#include "motion/convention.h"
#include "motion/vectors.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace inkplay;

namespace {

config::ParamSet with(const std::vector<std::pair<std::string, std::string>>& sets)
{
    std::vector<std::string> overrides;
    for (const auto& [k, v] : sets)
        overrides.push_back(k + "=" + v);
    return config::resolve_params("", overrides);
}

sim::Field uniform(int w, int h, float dx, float dy)
{
    sim::Field f{image::Plane(w, h), image::Plane(w, h)};
    f.dx.fill(dx);
    f.dy.fill(dy);
    return f;
}

/// The field of a similarity p -> s R(angle) p + t, as backward vectors q - p.
sim::Field similarity(int w, int h, double s, double angle, double tx, double ty)
{
    sim::Field f{image::Plane(w, h), image::Plane(w, h)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double qx = s * (std::cos(angle) * x - std::sin(angle) * y) + tx;
            const double qy = s * (std::sin(angle) * x + std::cos(angle) * y) + ty;
            f.dx.at(x, y) = float(qx - x);
            f.dy.at(x, y) = float(qy - y);
        }
    return f;
}

} // namespace

TEST_CASE("no_convention_is_guessed")
{
    CHECK_FALSE(motion::convention_of(with({}), "motion"));
    CHECK_THROWS_WITH_AS(motion::convention_of(with({{"motionVectors", "custom"}}), "motion"),
                         doctest::Contains("needs the channels"), Error);
}

TEST_CASE("the_blender_preset_is_cycles_vector_pass_and_a_users_part_wins")
{
    const auto c = motion::convention_of(with({{"motionVectors", "blender"}}), "motion");
    REQUIRE(c);
    CHECK(c->layer == "*.Vector");
    CHECK(c->x == "X");
    CHECK(c->y == "Y");
    CHECK_FALSE(c->forward);
    CHECK(c->y_up);
    const auto scaled = motion::convention_of(with({{"motionVectors", "blender"}, {"motionScale", "0.5"}}), "motion");
    CHECK(scaled->scale == 0.5f);
    CHECK(scaled->layer == "*.Vector");
}

TEST_CASE("the_vector_layer_is_found_by_its_ending_and_a_missing_one_names_the_file_and_its_layers")
{
    const auto c = *motion::convention_of(with({{"motionVectors", "blender"}}), "motion");
    const std::vector<std::string> names = {"R",
                                            "G",
                                            "B",
                                            "A",
                                            "ViewLayer.Vector.X",
                                            "ViewLayer.Vector.Y",
                                            "ViewLayer.Vector.Z",
                                            "ViewLayer.Vector.W",
                                            "ViewLayer.Depth.Z"};
    const motion::Channels ch = motion::find_channels(c, names, "shot.0001.exr");
    CHECK(ch.x == "ViewLayer.Vector.X");
    CHECK(ch.y == "ViewLayer.Vector.Y");
    REQUIRE(ch.reverse);
    CHECK(ch.reverse->first == "ViewLayer.Vector.Z");
    CHECK(ch.negate_reverse_x); // Z, W point to the next frame: -Z, -W
    CHECK_THROWS_WITH_AS(motion::find_channels(c, {"R", "G", "B", "A", "ViewLayer.Depth.Z"}, "shot.0007.exr"),
                         doctest::Contains("shot.0007.exr"), Error);
    CHECK_THROWS_WITH_AS(motion::find_channels(c, {"R", "G", "B", "A", "ViewLayer.Depth.Z"}, "shot.0007.exr"),
                         doctest::Contains("ViewLayer.Depth"), Error);
}

TEST_CASE("naming_a_presets_own_layer_finds_its_channels_once")
{
    // Nuke's preset names backward.u and backward.v; a user who also sets motionLayer to
    // `backward` means the same channels, not backward.backward.u.
    const auto c = *motion::convention_of(with({{"motionVectors", "nuke-backward"}, {"motionLayer", "backward"}}),
                                          "motion");
    const std::vector<std::string> names = {"R", "G", "B", "A", "backward.u", "backward.v", "forward.u", "forward.v"};
    const motion::Channels ch = motion::find_channels(c, names, "shot.0001.exr");
    CHECK(ch.x == "backward.u");
    CHECK(ch.y == "backward.v");
    REQUIRE(ch.reverse);
    CHECK(ch.reverse->first == "forward.u");
    // A custom layer still prefixes bare names, and a layer that holds the dotted name wins.
    const auto custom = *motion::convention_of(
        with({{"motionVectors", "custom"}, {"motionLayer", "mv"}, {"motionX", "x"}, {"motionY", "y"}}), "motion");
    CHECK(motion::find_channels(custom, {"R", "mv.x", "mv.y", "x", "y"}, "f.exr").x == "mv.x");
    const auto nested = *motion::convention_of(
        with({{"motionVectors", "nuke-backward"}, {"motionLayer", "pass"}}), "motion");
    CHECK(motion::find_channels(nested, {"R", "pass.backward.u", "pass.backward.v", "backward.u", "backward.v"}, "f.exr").x ==
          "pass.backward.u");
}

TEST_CASE("decoding_turns_pixels_y_up_into_sites_y_down_and_undoes_premultiplication")
{
    motion::Convention c;
    c.y_up = true;
    c.scale = 2.f;
    c.premultiplied = true;
    motion::Channels ch;
    image::Plane x(4, 2), y(4, 2), alpha(4, 2);
    x.fill(0.5f);
    y.fill(0.25f);
    alpha.fill(0.5f);
    alpha.at(3, 1) = 0.f;
    const sim::FrameVectors v = motion::decode({x, y}, ch, c, &alpha);
    CHECK(v.primary.dx.at(0, 0) == 2.f);  // 0.5 / 0.5 x 2
    CHECK(v.primary.dy.at(0, 0) == -1.f); // y up: negated
    CHECK(v.primary.dx.at(3, 1) == 0.f);  // no coverage: no motion
    CHECK_FALSE(v.reverse);
}

TEST_CASE("empty_sites_near_content_take_its_vectors_within_the_margin")
{
    sim::FrameVectors v;
    v.primary = uniform(20, 1, 0.f, 0.f);
    image::Plane alpha(20, 1);
    for (int x = 0; x < 5; ++x) {
        alpha.at(x, 0) = 1.f;
        v.primary.dx.at(x, 0) = 3.f;
    }
    motion::extend_into_empty(v, alpha, 4.f);
    CHECK(v.primary.dx.at(8, 0) == 3.f); // 4 sites out
    CHECK(v.primary.dx.at(9, 0) == 0.f); // 5: beyond the margin
}

TEST_CASE("inverting_a_forward_field_gives_where_content_came_from")
{
    const sim::Field forward = similarity(48, 40, 1.0, 0.0, 2.5, -1.25); // moves by (2.5, -1.25)
    const sim::Field b = motion::invert(forward);
    CHECK(b.dx.at(20, 20) == doctest::Approx(-2.5f));
    CHECK(b.dy.at(20, 20) == doctest::Approx(1.25f));
}

TEST_CASE("the_camera_fit_recovers_a_similarity_and_ignores_what_moves_on_its_own")
{
    const int w = 96, h = 64;
    sim::Field b = similarity(w, h, 1.02, 0.01, -3.0, 1.5);
    for (int y = 20; y < 40; ++y) // an object moving its own way
        for (int x = 30; x < 50; ++x) {
            b.dx.at(x, y) = 8.f;
            b.dy.at(x, y) = -6.f;
        }
    const sim::Affine fit = motion::fit_camera(b, image::MaskPlane(w, h));
    CHECK(fit.m[1] == doctest::Approx(1.02 * std::cos(0.01)).epsilon(1e-5));
    CHECK(fit.m[4] == doctest::Approx(1.02 * std::sin(0.01)).epsilon(1e-5));
    CHECK(fit.m[0] == doctest::Approx(-3.0).epsilon(1e-4));
    CHECK(fit.m[3] == doctest::Approx(1.5).epsilon(1e-4));
}

TEST_CASE("what_a_moving_disc_uncovers_is_fresh_and_the_rest_carries")
{
    // A square of content moving right by 4 sites a frame over a still background; each
    // frame has backward vectors and forward ones (Blender writes both).
    const int w = 64, h = 32;
    auto frame = [&](int left) {
        sim::FrameVectors v;
        v.primary = uniform(w, h, 0.f, 0.f);
        v.reverse = uniform(w, h, 0.f, 0.f);
        for (int y = 8; y < 24; ++y)
            for (int x = left; x < left + 16; ++x) {
                v.primary.dx.at(x, y) = -4.f; // it was 4 sites to the left
                v.reverse->dx.at(x, y) = 4.f; // it will be 4 to the right
            }
        return v;
    };
    const sim::FrameVectors before = frame(20), now = frame(24);
    const auto carry = motion::carry_between(&before, now, 1.f);
    REQUIRE(carry);
    CHECK(carry->fresh.at(22, 16) == 1); // behind the square: the background comes into view
    CHECK(carry->fresh.at(30, 16) == 0); // the square, carried
    CHECK(carry->fresh.at(50, 16) == 0); // the background
    CHECK(carry->fresh.at(22, 4) == 0);
    CHECK(carry->dx.at(30, 16) == -4.f);
    CHECK(carry->camera.m[0] == doctest::Approx(0.0)); // the camera stands
    CHECK(carry->camera.m[1] == doctest::Approx(1.0));
}

TEST_CASE("the_checks_sampler_is_the_one_the_carry_would_make_bit_for_bit")
{
    // A turning, zooming camera and a square that moves its own way: fresh sites behind
    // the square and past the edges, fractional positions everywhere.
    const int w = 72, h = 40;
    auto frame = [&](int left) {
        sim::FrameVectors v;
        v.primary = similarity(w, h, 1.01, 0.01, -1.3, 0.4);
        v.reverse = similarity(w, h, 1.0 / 1.01, -0.01, 1.3, -0.4);
        for (int y = 10; y < 26; ++y)
            for (int x = left; x < left + 14; ++x) {
                v.primary.dx.at(x, y) = -5.25f, v.primary.dy.at(x, y) = 1.5f;
                v.reverse->dx.at(x, y) = 5.25f, v.reverse->dy.at(x, y) = -1.5f;
            }
        return v;
    };
    const sim::FrameVectors before = frame(20), now = frame(25);
    const auto carry = motion::carry_between(&before, now, 1.f);
    REQUIRE(carry);
    REQUIRE(carry->sampler);
    int fresh = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            fresh += carry->fresh.at(x, y);
    CHECK(fresh > 20); // (the check found some: leave_fresh had work)
    const sim::Sampler made(carry->dx, carry->dy, carry->fresh);
    const sim::Sampler& shared = *carry->sampler;
    auto same = [](const auto& a, const auto& b) {
        for (int y = 0; y < a.height(); ++y)
            if (std::memcmp(a.row(y), b.row(y), sizeof(*a.row(y)) * size_t(a.width())) != 0)
                return false;
        return true;
    };
    CHECK(same(made.at, shared.at));
    CHECK(same(made.fx, shared.fx));
    CHECK(same(made.fy, shared.fy));
    CHECK(same(made.next, shared.next));
    CHECK(made.row_runs == shared.row_runs);
    CHECK(made.source_rows == shared.source_rows);
    REQUIRE(made.runs.size() == shared.runs.size());
    for (size_t i = 0; i < made.runs.size(); ++i) {
        const sim::Sampler::Run &a = made.runs[i], &b = shared.runs[i];
        CHECK((a.x0 == b.x0 && a.x1 == b.x1 && a.base == b.base && a.contiguous == b.contiguous));
    }
}

TEST_CASE("without_vectors_back_nothing_carries")
{
    sim::FrameVectors forward_only;
    forward_only.forward = true;
    forward_only.primary = uniform(8, 8, 1.f, 0.f);
    CHECK_FALSE(motion::carry_between(nullptr, forward_only, 1.f));
    CHECK(motion::carry_between(&forward_only, forward_only, 1.f)); // inverted from n-1's
}
