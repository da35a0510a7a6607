// Pigments (docs/pigments.md): Kubelka-Munk layers against their closed form and the
// two-flux equations they solve, the stacking formula, the non-negative least squares,
// the palette fit and its table.

#include "sim/pigment/kubelka_munk.h"
#include "sim/pigment/palette_fit.h"
#include "sim/pigment/pigments.h"
#include "sim/render.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace inkplay;
using sim::km::Layer;

namespace {

/// The two-flux equations solved without the closed form: the layer cut into many thin
/// slices, each reflecting S dx and absorbing K dx of what crosses it, stacked.
Layer sliced(float k, float s, float x)
{
    const int slices = 4096;
    const double dx = double(x) / slices;
    double r = 0, t = 1;  // the stack so far (nothing)
    const double rs = s * dx, ts = 1 - (k + s) * dx;
    for (int i = 0; i < slices; ++i) {
        const double bounce = 1 / (1 - rs * r);
        const double nr = rs + ts * ts * r * bounce, nt = ts * t * bounce;
        r = nr, t = nt;
    }
    return {float(r), float(t)};
}

sim::Palette palette_of(std::initializer_list<const char*> names)
{
    sim::Palette p;
    for (const char* n : names)
        p.pigments.push_back(*sim::find_pigment(n));
    return p;
}

float colour_error(const std::array<float, 3>& a, const std::array<float, 3>& b)
{
    return std::max({std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]), std::fabs(a[2] - b[2])});
}

}  // namespace

TEST_CASE("a_layer_reflects_and_transmits_what_the_closed_form_and_the_two_flux_equations_give")
{
    for (float k : {0.f, 0.06f, 0.86f, 3.45f})
        for (float s : {0.f, 0.005f, 0.38f, 1.43f})
            for (float x : {0.f, 0.25f, 1.f, 3.f}) {
                CAPTURE(k);
                CAPTURE(s);
                CAPTURE(x);
                const Layer l = sim::km::layer(k, s, x);
                const Layer thin = sliced(k, s, x);
                CHECK(l.r == doctest::Approx(thin.r).epsilon(2e-3).scale(1));
                CHECK(l.t == doctest::Approx(thin.t).epsilon(2e-3).scale(1));
                CHECK(l.r + l.t <= 1.f + 1e-6f);  // nothing made out of nothing
                if (s == 0.f)                       // no scattering: Beer-Lambert
                    CHECK(l.t == doctest::Approx(std::exp(-k * x)).epsilon(1e-6));
                if (k == 0.f)                       // no absorption: all light comes out
                    CHECK(l.r + l.t == doctest::Approx(1.f).epsilon(1e-6));
            }
    // Curtis' a, b, c directly, for a pigment of his table (Indian Red, green).
    const double k = 1.07, s = 0.38, x = 0.7, a = 1 + k / s, b = std::sqrt(a * a - 1);
    const double c = a * std::sinh(b * s * x) + b * std::cosh(b * s * x);
    CHECK(sim::km::layer(float(k), float(s), float(x)).r == doctest::Approx(std::sinh(b * s * x) / c).epsilon(1e-5));
    CHECK(sim::km::layer(float(k), float(s), float(x)).t == doctest::Approx(b / c).epsilon(1e-5));
    // Thick: the layer's own colour, R = a - b; opaque.
    const Layer thick = sim::km::layer(float(k), float(s), 200.f);
    CHECK(thick.r == doctest::Approx(a - b).epsilon(1e-5));
    CHECK(thick.t < 1e-12f);
}

TEST_CASE("layers_stack_by_the_two_layer_formula_and_a_layer_is_two_halves_of_itself")
{
    const Layer top{0.2f, 0.7f}, bottom{0.5f, 0.1f};
    const Layer both = sim::km::stack(top, bottom);
    CHECK(both.r == doctest::Approx(0.2 + 0.49 * 0.5 / (1 - 0.1)));
    CHECK(both.t == doctest::Approx(0.07 / 0.9));
    // A layer of thickness x1 + x2 is the x1 layer stacked on the x2 one (the closed
    // form solves the same equations both ways).
    for (float k : {0.1f, 1.5f})
        for (float s : {0.f, 0.05f, 1.f}) {
            const Layer whole = sim::km::layer(k, s, 1.2f);
            const Layer parts = sim::km::stack(sim::km::layer(k, s, 0.7f), sim::km::layer(k, s, 0.5f));
            CHECK(parts.r == doctest::Approx(whole.r).epsilon(1e-5).scale(1e-6));
            CHECK(parts.t == doctest::Approx(whole.t).epsilon(1e-5));
        }
    // On black paper a layer shows its own reflectance; on white, a clear one is white.
    const Layer l = sim::km::layer(0.5f, 0.3f, 1.f);
    CHECK(sim::km::over(l, 0.f) == doctest::Approx(l.r));
    CHECK(sim::km::over(sim::km::layer(0.f, 0.f, 1.f), 1.f) == doctest::Approx(1.f));
    // Glazing is not adding: rose over dried ultramarine differs from the two mixed.
    const auto& rose = *sim::find_pigment("Quinacridone Rose");
    const auto& blue = *sim::find_pigment("french_ultramarine");
    const float glazed = sim::km::over(
        sim::km::stack(sim::km::layer(rose.k[2], rose.s[2], 1.f), sim::km::layer(blue.k[2], blue.s[2], 1.f)), 1.f);
    const float mixed = sim::km::over(sim::km::layer(rose.k[2] + blue.k[2], rose.s[2] + blue.s[2], 1.f), 1.f);
    CHECK(std::fabs(glazed - mixed) > 1e-3f);
}

TEST_CASE("non_negative_least_squares_meets_its_optimality_conditions")
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.f, 2.f);
    for (int n = 1; n <= sim::Palette::kMaxPigments; ++n)
        for (int trial = 0; trial < 200; ++trial) {
            std::array<float, 3> a[sim::Palette::kMaxPigments], b{u(rng), u(rng), u(rng)};
            for (int j = 0; j < n; ++j)
                a[j] = {std::fabs(u(rng)), std::fabs(u(rng)), std::fabs(u(rng))};
            float x[sim::Palette::kMaxPigments];
            sim::nnls3(a, n, b, x);
            // KKT: x >= 0; the gradient A^T (A x - b) is >= 0 where x = 0 and 0 where x > 0.
            double r[3];
            for (int c = 0; c < 3; ++c) {
                r[c] = -b[c];
                for (int j = 0; j < n; ++j)
                    r[c] += a[j][c] * x[j];
            }
            for (int j = 0; j < n; ++j) {
                CAPTURE(n);
                CAPTURE(trial);
                const double g = a[j][0] * r[0] + a[j][1] * r[1] + a[j][2] * r[2];
                CHECK(x[j] >= 0.f);
                if (x[j] > 1e-6f)
                    CHECK(std::fabs(g) < 1e-4);
                else
                    CHECK(g > -1e-4);
            }
        }
}

TEST_CASE("the_palette_fit_reproduces_the_colours_its_pigments_can_show")
{
    const sim::Palette p = palette_of({"french-ultramarine", "burnt-umber", "quinacridone-rose", "hansa-yellow"});
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.f, 1.5f);
    float worst = 0.f;
    for (int trial = 0; trial < 1000; ++trial) {
        float amounts[4];
        for (float& a : amounts)
            a = u(rng) < 0.5f ? 0.f : u(rng);  // (some pigments absent: the fit's edges)
        const auto colour = sim::palette_colour(p, amounts);
        float fitted[sim::Palette::kMaxPigments];
        sim::fit_colour(p, colour, fitted);
        worst = std::max(worst, colour_error(sim::palette_colour(p, fitted), colour));
    }
    MESSAGE("worst error on colours the palette shows: " << worst);
    CHECK(worst < 1e-3f);
    // Over the sRGB cube's interior (0.1 .. 0.9): the dyes show every colour; six of
    // Curtis' pigments the most of it; what a palette cannot show, it comes near.
    const sim::Palette dyes = palette_of({"dye-cyan", "dye-magenta", "dye-yellow"});
    const sim::Palette six = palette_of({"quinacridone-rose", "cadmium-yellow", "cerulean-blue", "burnt-umber",
                                         "french-ultramarine", "hookers-green"});
    for (auto [palette, mean_below, worst_below] : {std::tuple{&dyes, 1e-4, 1e-4}, {&six, 0.05, 0.4}}) {
        double sum = 0, most = 0;
        int n = 0;
        for (float r = 0.1f; r < 0.95f; r += 0.1f)
            for (float g = 0.1f; g < 0.95f; g += 0.1f)
                for (float b = 0.1f; b < 0.95f; b += 0.1f, ++n) {
                    float fitted[sim::Palette::kMaxPigments];
                    sim::fit_colour(*palette, {r, g, b}, fitted);
                    const double e = colour_error(sim::palette_colour(*palette, fitted), {r, g, b});
                    sum += e;
                    most = std::max(most, e);
                }
        MESSAGE(palette->pigments.size() << " pigments over the cube's interior: mean error " << sum / n << ", worst "
                                         << most);
        CHECK(sum / n < mean_below);
        CHECK(most < worst_below);
    }
    // A colour darker than a palette's mixes: bounded amounts, at the bound, the darkest
    // mix of that hue the bound allows (uncapped, this palette fitted them with up to 5
    // and 8 units of cerulean).
    const sim::Palette two = palette_of({"indian-red", "cerulean-blue"});
    for (const std::array<float, 3>& dark : {std::array{0.02f, 0.002f, 0.002f}, std::array{0.f, 0.f, 0.f}}) {
        float fitted[sim::Palette::kMaxPigments];
        sim::fit_colour(two, dark, fitted);
        const float most = std::max(fitted[0], fitted[1]);
        MESSAGE("a colour out of reach: amounts " << fitted[0] << ", " << fitted[1]);
        CHECK(most == doctest::Approx(sim::kMaxFitAmount).epsilon(1e-6));
    }
}

TEST_CASE("the_palette_table_gives_the_fit_between_its_nodes")
{
    const sim::Palette p = palette_of({"french-ultramarine", "burnt-umber", "quinacridone-rose", "hansa-yellow"});
    const sim::PaletteTable table(p);
    double worst = 0, sum = 0;
    int n = 0;
    for (float r = 0.05f; r < 1.f; r += 0.0731f)
        for (float g = 0.05f; g < 1.f; g += 0.0731f)
            for (float b = 0.05f; b < 1.f; b += 0.0731f) {
                float fitted[sim::Palette::kMaxPigments], looked_up[sim::Palette::kMaxPigments];
                sim::fit_colour(p, {r, g, b}, fitted);
                const auto direct = sim::palette_colour(p, fitted);
                if (colour_error(direct, {r, g, b}) > 0.02f)
                    continue;  // (outside what the palette shows, the fit need not be smooth)
                table.amounts({r, g, b}, looked_up);
                const double e = colour_error(sim::palette_colour(p, looked_up), direct);
                worst = std::max(worst, e);
                sum += e;
                ++n;
            }
    MESSAGE(n << " colours the palette shows: table vs fit worst " << worst << ", mean " << sum / n);
    CHECK(n > 300);
    CHECK(worst < 0.02);
    CHECK(sum / n < 0.003);
}

TEST_CASE("the_library_holds_curtis_pigments_by_name_and_checks_new_ones")
{
    CHECK(sim::published_pigments().size() == 15);  // Curtis' twelve and three dyes
    const sim::Pigment* p = sim::find_pigment("French Ultramarine");
    REQUIRE(p);
    CHECK(p->name == "french-ultramarine");
    CHECK(p->granularity == doctest::Approx(0.91f));
    CHECK(sim::find_pigment("burnt_umber") == sim::find_pigment("burnt-umber"));
    CHECK_FALSE(sim::find_pigment("unobtainium"));
    sim::Pigment mine{"french-ultramarine", {0.1f, 0.2f, 0.3f}, {0.f, 0.f, 0.f}, 0.02f, 1.f, 0.5f};
    CHECK(sim::find_pigment("french ultramarine", {mine})->k[0] == 0.1f);  // a config's own wins
    CHECK(sim::pigment_problem(mine).empty());
    sim::Pigment bad = mine;
    bad.k = {0.f, 0.f, 0.f};
    CHECK(sim::pigment_problem(bad).find("water") != std::string::npos);
    bad = mine;
    bad.s[1] = -0.1f;
    CHECK(!sim::pigment_problem(bad).empty());
    bad = mine;
    bad.granularity = 1.5f;
    CHECK(sim::pigment_problem(bad).find("granularity") != std::string::npos);
}

TEST_CASE("a_palette_renders_each_site_as_its_pigments_layer_over_the_paper")
{
    const auto palette = std::make_shared<sim::Palette>(palette_of({"indian-red", "cerulean-blue"}));
    palette->paper = {0.9f, 0.85f, 0.8f};
    sim::State st(5, 3, sim::Channels{2});
    for (int i = 0; i < 2; ++i)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 5; ++x) {
                st.px[size_t(i)].at(x, y) = 0.1f * float(x + i);
                st.pf[size_t(i)].at(x, y) = 0.2f * float(y);
                st.ps[size_t(i)].at(x, y) = 0.05f * float(i);
            }
    st.rho.fill(0.5f);
    st.s.fill(2.f);
    sim::InkParams params;
    params.palette = palette;
    const sim::Rendered out = sim::render(st, params);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            float amounts[2];
            for (int i = 0; i < 2; ++i)
                amounts[i] = 0.1f * float(x + i) + 0.2f * float(y) * 0.5f + 0.05f * float(i) * 2.f;
            const auto expected = sim::palette_colour(*palette, amounts);
            for (int c = 0; c < 3; ++c)
                CHECK(out.rgba[size_t(c)].at(x, y) == doctest::Approx(expected[size_t(c)]).epsilon(1e-6));
            CHECK(out.rgba[3].at(x, y) == 1.f);
        }
    // A wash over a dried one (glazing): the two layers stacked, not their amounts mixed.
    st.layer_washes();
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            st.under[1].at(x, y) = 0.3f * float(y);  // cerulean dried under
    const sim::Rendered glazed = sim::render(st, params);
    float most = 0.f;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            float amounts[2], dried[2] = {0.f, 0.3f * float(y)}, mixed[2];
            for (int i = 0; i < 2; ++i) {
                amounts[i] = 0.1f * float(x + i) + 0.2f * float(y) * 0.5f + 0.05f * float(i) * 2.f;
                mixed[i] = amounts[i] + dried[i];
            }
            for (int c = 0; c < 3; ++c) {
                auto layer_of = [&](const float* a) {
                    return sim::km::layer(a[0] * palette->pigments[0].k[size_t(c)] + a[1] * palette->pigments[1].k[size_t(c)],
                                          a[0] * palette->pigments[0].s[size_t(c)] + a[1] * palette->pigments[1].s[size_t(c)], 1.f);
                };
                const float stacked = sim::km::over(sim::km::stack(layer_of(amounts), layer_of(dried)), palette->paper[size_t(c)]);
                CHECK(glazed.rgba[size_t(c)].at(x, y) == doctest::Approx(stacked).epsilon(1e-6));
                most = std::max(most, std::fabs(stacked - sim::palette_colour(*palette, mixed)[size_t(c)]));
            }
        }
    CHECK(most > 0.01f);  // and that is not the same as mixing them
    // No pigment: the paper.
    CHECK(out.rgba[0].at(0, 0) != doctest::Approx(0.9f));  // (x = 0, i = 1 has some)
    sim::State bare(2, 2, sim::Channels{2});
    const sim::Rendered paper = sim::render(bare, params);
    CHECK(paper.rgba[1].at(1, 1) == doctest::Approx(0.85f));
}
