// Papers per object (docs/art-direction.md "Papers per object"): the config's blocks,
// a shot's values on another paper, and the blend of the textures.

#include "art/direction.h"
#include "config/param_set.h"
#include "config/presets.h"
#include "sim/paper/paper_blend.h"
#include "sim/state.h"

#include <doctest/doctest.h>

#include <sstream>

using namespace inkplay;

namespace {

config::ParamSet read(const std::string& text, std::vector<config::Diagnostic>& errors)
{
    config::ParamSet params;
    std::istringstream in(text);
    config::read_config_text(in, "papers.txt", params, errors);
    if (errors.empty())
        config::apply_presets(params);
    return params;
}

sim::PaperTextures uniform_paper(int w, int h, float v)
{
    sim::PaperTextures p{image::Plane(w, h), image::Plane(w, h), image::Plane(w, h), image::Plane(w, h)};
    for (image::Plane* t : {&p.grain, &p.alum, &p.pinning, &p.relief})
        t->fill(v);
    return p;
}

}  // namespace

TEST_CASE("a_block_adds_its_lines_to_the_objects_or_mattes_it_names")
{
    std::vector<config::Diagnostic> errors;
    const auto params = read("object waterAmount, prop*, 0.5\n"
                             "[object hero*]\nwaterAmount, 3\n  paper , Xuan\n"
                             "[matte alpha2.A]\nwaterAmount, 1.5\n"
                             "[shot]\nstepsPerFrame, 7\n",
                             errors);
    REQUIRE(errors.empty());
    CHECK(params.values("object waterAmount") == std::vector<std::string>{"prop*", "0.5", "hero*", "3"});
    CHECK(params.values("matte waterAmount") == std::vector<std::string>{"alpha2.A", "1.5"});
    CHECK(params.values("object paper") == std::vector<std::string>{"hero*", "Xuan"});
    CHECK(params.integer("stepsPerFrame") == 7);  // after [shot]: the shot's again
    const art::Direction d = art::direction_of(params);
    CHECK(d.papers() == std::vector<std::string>{"xuan"});
}

TEST_CASE("a_shot_on_another_paper_keeps_what_the_user_set_and_takes_the_papers_values_or_defaults")
{
    std::vector<config::Diagnostic> errors;
    auto params = read("paper, cold-press\nk2, 0.33\n", errors);
    REQUIRE(errors.empty());
    CHECK(params.real("k1") == 0.05);  // cold-press'
    const config::ParamSet xuan = config::with_paper(params, "xuan");
    CHECK(xuan.text("paper") == "xuan");
    CHECK(xuan.real("k2") == 0.33);            // the user's
    CHECK(xuan.real("q1") == 0.03);            // xuan's
    CHECK(xuan.origin("k1") == "default");     // xuan sets no k1: not cold-press' 0.05
    CHECK(xuan.real("k1") == std::stod(config::find_param("k1")->default_value));
    CHECK(xuan.real("feltStrength") == 0);     // the recipe too
    CHECK(params.real("q1") == 0.12);          // the shot's own untouched
}

TEST_CASE("a_papers_own_values_come_before_the_explicit_overrides_of_the_same_object")
{
    std::vector<config::Diagnostic> errors;
    const auto params = read("paper, hot-press\n[object hero*]\nk2, 0.3\npaper, xuan\n", errors);
    REQUIRE(errors.empty());
    const art::Direction d = art::direction_of(params);
    std::vector<std::pair<std::string, float>> k2;
    for (const art::Override& o : d.overrides)
        if (o.param == "k2")
            k2.push_back({o.name, o.value});
    REQUIRE(k2.size() == 2);
    CHECK(k2[0].second == 0.1f);  // xuan's
    CHECK(k2[1].second == 0.3f);  // the block's, applied after: it wins
    CHECK(d.overrides[0].param == "paper");
    // hot-press and xuan differ in k1, k2, k4, q1 and epsilonS; only those are directed
    CHECK(d.params() == std::vector<std::string>{"k1", "k2", "k4", "q1", "epsilonS"});
}

TEST_CASE("papers_blend_by_coverage_exactly_at_its_ends_and_start_from_the_shots_own_each_frame")
{
    const int w = 3, h = 1;
    sim::State st(w, h);
    st.own_paper = uniform_paper(w, h, 0.2f);
    const std::vector<sim::PaperTextures> papers = {uniform_paper(w, h, 0.9f), uniform_paper(w, h, 0.6f)};
    std::vector<sim::PaperLayer> layers(2);
    layers[0] = {0, image::Plane(w, h)};
    layers[1] = {1, image::Plane(w, h)};
    const float first[] = {0.f, 1.f, 0.5f}, second[] = {0.f, 0.f, 1.f};
    for (int x = 0; x < w; ++x)
        layers[0].coverage.at(x, 0) = first[x], layers[1].coverage.at(x, 0) = second[x];
    sim::blend_papers(st, papers, layers);
    for (const image::Plane* t : {&st.grain, &st.alum, &st.pinning, &st.relief}) {
        CHECK(t->at(0, 0) == 0.2f);  // no object: the shot's own, bit for bit
        CHECK(t->at(1, 0) == 0.9f);  // fully inside the first
        CHECK(t->at(2, 0) == 0.6f);  // the second over a half of the first: the second
    }
    layers[1].coverage.at(2, 0) = 0.f;
    sim::blend_papers(st, papers, layers);  // the next frame starts from the own paper again
    CHECK(st.grain.at(2, 0) == doctest::Approx(0.55f));
    CHECK(st.own_paper->grain.at(2, 0) == 0.2f);
}
