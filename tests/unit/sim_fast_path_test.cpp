// The fast kernels (src/sim/step/fast/) against the plain phases they replace: every
// plane of the state, bit for bit, over scenes that reach every branch.

#include "sim_helpers.h"
#include "sim/pigment/palette_fit.h"
#include "sim/site_params.h"

#include <doctest/doctest.h>

#include <cstring>
#include <functional>
#include <memory>
#include <tuple>
#include <string>

using namespace inkplay;
using namespace inkplay::test;

namespace {

/// The first plane (and site) where two states differ, or "".
std::string first_difference(const sim::State& a, const sim::State& b)
{
    std::string where;
    std::vector<const image::Plane*> planes;
    sim::for_each_plane(a, [&](const std::string&, const image::Plane& p) { planes.push_back(&p); });
    size_t k = 0;
    sim::for_each_plane(b, [&](const std::string& name, const image::Plane& q) {
        const image::Plane& p = *planes[k++];
        for (int y = 0; y < p.height() && where.empty(); ++y)
            for (int x = 0; x < p.width() && where.empty(); ++x)
                if (std::memcmp(&p.row(y)[x], &q.row(y)[x], sizeof(float)) != 0)
                    where = name + " at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
    });
    std::vector<const image::PlaneT<std::uint8_t>*> masks;
    sim::for_each_mask(a, [&](const std::string&, const auto& m) { masks.push_back(&m); });
    k = 0;
    sim::for_each_mask(b, [&](const std::string& name, const auto& m) {
        const auto& n = *masks[k++];
        for (int y = 0; y < m.height() && where.empty(); ++y)
            if (std::memcmp(m.row(y), n.row(y), m.width()) != 0)
                where = name + " in row " + std::to_string(y);
    });
    return where;
}

using Scene = std::function<void(sim::Simulation&, int step)>;

void check_scene(const sim::InkParams& params, int w, int h, int steps, const Scene& scene, bool periodic = false,
                 sim::Channels channels = {})
{
    sim::Simulation fast(w, h, params, channels), plain(w, h, params, channels);
    plain.set_reference_path(true);
    for (auto* s : {&fast, &plain}) {
        s->mutable_state().periodic = periodic;
        textured_paper(*s, 3);
    }
    int wet_steps = 0;
    for (int step = 0; step < steps; ++step) {
        for (auto* s : {&fast, &plain}) {
            scene(*s, step);
            s->step();
        }
        const std::string diff = first_difference(fast.state(), plain.state());
        INFO("step ", step + 1, ": ", diff);
        REQUIRE(diff.empty());
        wet_steps += fast.total_water() > 0;
    }
    CHECK(wet_steps >= steps / 2);  // the scene had water to compare
}

}  // namespace

TEST_CASE("the_fast_kernels_equal_the_plain_phases_bit_for_bit")
{
    const sim::InkParams defaults = default_params();
    SUBCASE("a disc spreading and drying, with a second stroke over it")
    {
        check_scene(defaults, 83, 59, 160, [](sim::Simulation& s, int step) {
            if (step == 0)
                s.deposit(disc_stamp(83, 59, 30, 28, 11, 2.5f));
            if (step == 60)
                s.deposit(disc_stamp(83, 59, 45, 30, 9, 1.5f, 0.3f, 0.8f));
        });
    }
    SUBCASE("directed: receptivity and both evaporations per site (art direction)")
    {
        check_scene(defaults, 71, 53, 140, [](sim::Simulation& s, int step) {
            if (step != 0 && step != 70)
                return;
            sim::SitePlanes planes;
            planes.lambda = image::Plane(71, 53);
            planes.epsilon_s = image::Plane(71, 53);
            planes.epsilon_b = image::Plane(71, 53);
            planes.mu = image::Plane(71, 53);
            planes.xi = image::Plane(71, 53);
            planes.eta = image::Plane(71, 53);
            planes.omega = image::Plane(71, 53);
            planes.k[1] = image::Plane(71, 53);
            planes.k[3] = image::Plane(71, 53);
            planes.q1 = image::Plane(71, 53);
            planes.gamma = image::Plane(71, 53);
            planes.speed_scale = image::Plane(71, 53);  // up to 3: advection needs its second buffer
            for (int y = 0; y < 53; ++y)
                for (int x = 0; x < 71; ++x) {  // ramps across and down, a different one each time
                    const float t = float(x) / 70.f, u = float(y) / 52.f;
                    planes.lambda->at(x, y) = 0.3f + 0.7f * (step ? u : t);
                    planes.epsilon_s->at(x, y) = 0.008f * (step ? t : u);
                    planes.epsilon_b->at(x, y) = 0.05f * t * u;
                    planes.mu->at(x, y) = 0.05f + 0.3f * u;
                    planes.xi->at(x, y) = 2.f * t;
                    planes.eta->at(x, y) = 0.01f * t * (1.f - u);
                    planes.omega->at(x, y) = 0.6f + 1.2f * t;
                    planes.k[1]->at(x, y) = 0.6f * u;
                    planes.k[3]->at(x, y) = 0.1f + 0.5f * t;
                    planes.q1->at(x, y) = 0.05f + 0.3f * t * u;
                    planes.gamma->at(x, y) = 0.9f * u;
                    planes.speed_scale->at(x, y) = 1.f + 2.f * t;
                }
            s.direct(std::move(planes));
            s.deposit(disc_stamp(71, 53, step ? 40.f : 28.f, 26, 12, 2.5f));
        });
    }
    SUBCASE("directed: one of the fixture's rates and one of the hindrance's alone, three pigments and two")
    {
        for (int pigments : {3, 2}) {
            const sim::Channels channels{pigments};
            check_scene(
                defaults, 60, 44, 100,
                [&](sim::Simulation& s, int step) {
                    if (step != 0)
                        return;
                    sim::SitePlanes planes;
                    planes.eta = image::Plane(60, 44);
                    planes.varsigma = image::Plane(60, 44);
                    planes.speed_scale = image::Plane(60, 44);  // at most 1.85: advection in place
                    for (int y = 0; y < 44; ++y)
                        for (int x = 0; x < 60; ++x) {
                            planes.eta->at(x, y) = 0.02f * float(x) / 59.f;
                            planes.varsigma->at(x, y) = 0.002f + 0.05f * float(y) / 43.f;
                            planes.speed_scale->at(x, y) = 1.2f + 0.6f * float(y) / 43.f;
                        }
                    s.direct(std::move(planes));
                    s.deposit(disc_stamp_with(channels, 60, 44, 30, 22, 11, 2.5f));
                },
                false, channels);
        }
    }
    SUBCASE("fast evaporation, over-relaxed, much glue: sites run dry and fix")
    {
        sim::InkParams p = defaults;
        p.epsilon_s = 0.01f;
        p.omega = 1.8f;
        p.xi = 3.f;
        p.eta = 0.f;
        check_scene(p, 64, 48, 120, [](sim::Simulation& s, int step) {
            if (step % 40 == 0)
                s.deposit(disc_stamp(64, 48, 20.f + step / 4.f, 24, 8, 3.f, 0.5f, 1.f));
        });
    }
    SUBCASE("no psi ramp and no glue ramp (the step branches of smoothstep)")
    {
        sim::InkParams p = defaults;
        p.alpha = 0.f;
        p.mu = 0.f;
        p.xi = 0.f;
        check_scene(p, 50, 40, 80, [](sim::Simulation& s, int step) {
            if (step == 0)
                s.deposit(disc_stamp(50, 40, 25, 20, 9, 2.f));
        });
    }
    SUBCASE("fast flow against the closed canvas edge: back traces leave the canvas")
    {
        sim::InkParams p = defaults;
        p.initial_velocity[0] = -0.4f;
        p.initial_velocity[1] = 0.3f;
        p.pf_back_distribution = 6.f;
        check_scene(p, 48, 40, 80, [](sim::Simulation& s, int step) {
            if (step == 0 || step == 30)
                s.deposit(disc_stamp(48, 40, 6, 34, 7, 3.f));
        });
    }
    SUBCASE("two pigments and one: constituent counts the fused loops are not compiled for")
    {
        for (int pigments : {2, 1}) {
            CAPTURE(pigments);
            const sim::Channels channels{pigments};
            check_scene(
                defaults, 70, 45, 90,
                [&](sim::Simulation& s, int step) {
                    if (step == 0)
                        s.deposit(disc_stamp_with(channels, 70, 45, 30, 22, 10, 2.5f));
                },
                false, channels);
        }
    }
    SUBCASE("a palette's pigments settling and lifting: three (the fused loops, with and without the alpha "
            "pigment), two and six, then clear water")
    {
        const char* library[] = {"french-ultramarine", "burnt-umber", "hansa-yellow",
                                 "quinacridone-rose", "cerulean-blue", "phthalo-green"};
        // (a palette's shot that accumulates carries no alpha pigment; one that follows does)
        for (auto [n, r, d, a] : {std::tuple{3, 0.5f, false, false}, {3, 60.f, true, false}, {3, 0.5f, false, true},
                                  {3, 60.f, true, true}, {2, 0.5f, false, false}, {6, 60.f, false, false}}) {
            const int pigments = n;  // (copies: clang's lambdas may not capture a structured binding)
            const float rate = r;
            const bool directed = d;
            CAPTURE(pigments);
            CAPTURE(rate);
            CAPTURE(directed);
            CAPTURE(a);
            const sim::Channels channels{pigments, a};
            sim::InkParams p = defaults;
            auto palette = std::make_shared<sim::Palette>();
            for (int i = 0; i < pigments; ++i)
                palette->pigments.push_back(*sim::find_pigment(library[i]));
            p.palette = palette;
            p.pigment_rate = rate;  // (60: the rates clamp at 1)
            check_scene(
                p, 61, 47, 120,
                [&](sim::Simulation& s, int step) {
                    if (step == 0) {
                        s.deposit(disc_stamp_with(channels, 61, 47, 26, 22, 10, 2.5f));
                        if (directed) {  // the fixture's rates per site: the directed fused loop
                            sim::SitePlanes planes;
                            for (auto* plane : {&planes.mu, &planes.xi, &planes.eta}) {
                                *plane = image::Plane(61, 47);
                                for (int y = 0; y < 47; ++y)
                                    for (int x = 0; x < 61; ++x)
                                        (*plane)->at(x, y) = 0.01f * float(1 + (x + y) % 7);
                            }
                            s.direct(std::move(planes));
                        }
                    }
                    if (step == 50) {  // clear water over the drying disc: lifting
                        sim::Stamp water = disc_stamp_with(channels, 61, 47, 32, 24, 8, 2.f);
                        for (int c = 0; c < pigments; ++c)
                            water.conc[size_t(c)].fill(0.f);
                        s.deposit(water);
                    }
                },
                false, channels);
        }
    }
    SUBCASE("a palette's wash dried, then another over it: the dried one becomes the layer under (glazing)")
    {
        const sim::Channels channels{3, false};
        sim::InkParams p = defaults;
        p.epsilon_s = 0.02f;  // (dries within the scene)
        auto palette = std::make_shared<sim::Palette>();
        for (const char* name : {"french-ultramarine", "burnt-umber", "hansa-yellow"})
            palette->pigments.push_back(*sim::find_pigment(name));
        p.palette = palette;
        p.pigment_rate = 0.5f;
        int dried_steps = 0;
        check_scene(
            p, 53, 41, 190,
            [&](sim::Simulation& s, int step) {
                if (step == 0)
                    s.deposit(disc_stamp_with(channels, 53, 41, 22, 20, 8, 1.f));
                if (step == 100)
                    s.deposit(disc_stamp_with(channels, 53, 41, 28, 22, 8, 1.f));
                if (step == 99 || step == 189) {  // dried: little under; then the first wash is under the second
                    double under = 0;
                    for (int y = 0; y < 41; ++y)
                        for (int x = 0; x < 53; ++x)
                            under += s.state().under[0].at(x, y);
                    dried_steps += step == 99 ? under < 5.0 : under > 20.0;  // (99: only the fronts' flicker)
                }
            },
            false, channels);
        CHECK(dried_steps == 4);  // (both checks, both paths)
    }
    SUBCASE("a frame's velocity field, deposits onto water still on the surface")
    {
        // A swirl around the disc's centre, fast enough near its rim for the lattice's
        // speed limit; strokes on consecutive steps, so that the deposit mixes into
        // surface water that has not seeped yet and the seep imposes on sites that
        // were wet before.
        auto swirling = [](float cx, float cy, float radius, float water) {
            sim::Stamp s = disc_stamp(72, 52, cx, cy, radius, water);
            std::array<image::Plane, 2> v{image::Plane(72, 52), image::Plane(72, 52)};
            for (int y = 0; y < 52; ++y)
                for (int x = 0; x < 72; ++x) {
                    v[0].at(x, y) = -(y - cy) * 0.08f;
                    v[1].at(x, y) = (x - cx) * 0.08f;
                }
            s.velocity = std::move(v);
            return s;
        };
        check_scene(defaults, 72, 52, 70, [&](sim::Simulation& s, int step) {
            if (step <= 2 || step == 25)
                s.deposit(swirling(30.f + 4.f * step / 25.f, 26, 12, 6.f));
        });
    }
    SUBCASE("an imposed velocity on a periodic canvas")
    {
        sim::InkParams p = defaults;
        p.initial_velocity[0] = 0.3f;
        p.initial_velocity[1] = -0.2f;
        check_scene(
            p, 48, 40, 80,
            [](sim::Simulation& s, int step) {
                if (step == 0 || step == 30)
                    s.deposit(disc_stamp(48, 40, 8, 34, 7, 2.5f));
            },
            true);
    }
}
