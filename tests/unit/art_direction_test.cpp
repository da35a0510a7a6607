// Art direction (src/art/): Cryptomatte decoding and the parameter maps' config.

#include "art/cryptomatte.h"
#include "art/direction.h"
#include "common/error.h"
#include "config/param_set.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <sstream>

using namespace inkplay;
using namespace inkplay::art;

namespace {

config::ParamSet read(const std::string& text, std::vector<config::Diagnostic>& errors)
{
    config::ParamSet params;
    std::istringstream in(text);
    config::read_config_text(in, "art.txt", params, errors);
    return params;
}

std::string all(const std::vector<config::Diagnostic>& errors)
{
    std::string s;
    for (const auto& d : errors)
        s += d.str() + "\n";
    return s;
}

/// What Blender 3.4 wrote for tests/blender/scene.py's two objects (its manifest).
const std::vector<std::pair<std::string, std::string>> kBlenderHeader = {
    {"cryptomatte/542cafa/conversion", "uint32_to_float32"},
    {"cryptomatte/542cafa/hash", "MurmurHash3_32"},
    {"cryptomatte/542cafa/manifest", R"({"hero_sphere":"6bb4880b","prop_cylinder":"c05f7c86"})"},
    {"cryptomatte/542cafa/name", "ViewLayer.CryptoObject"},
};

}  // namespace

TEST_CASE("murmur3_32_gives_the_ids_blender_wrote_and_the_reference_vectors")
{
    CHECK(murmur3_32("hero_sphere") == 0x6bb4880bu);    // Blender 3.4's manifest
    CHECK(murmur3_32("prop_cylinder") == 0xc05f7c86u);
    CHECK((murmur3_32("ViewLayer.CryptoObject") >> 4) == 0x542cafau);  // the metadata key: its first 7 hex digits
    CHECK(murmur3_32("") == 0u);  // MurmurHash3_x86_32's published vectors
    CHECK(murmur3_32("", 1) == 0x514e28b7u);
    CHECK(murmur3_32("The quick brown fox jumps over the lazy dog") == 0x2e4ff723u);
}

TEST_CASE("an_id_is_the_hash_as_a_float_never_a_denormal_infinity_or_nan")
{
    const float id = id_from_hash(0x6bb4880bu);
    std::uint32_t bits;
    std::memcpy(&bits, &id, 4);
    CHECK(bits == 0x6bb4880bu);  // an ordinary exponent: the bits themselves
    for (std::uint32_t h : {0x00000001u, 0x007fffffu, 0x7f800000u, 0xff800001u, 0x80000000u}) {
        const float f = id_from_hash(h);
        CHECK(std::isnormal(f));
    }
}

TEST_CASE("blenders_header_parses_and_a_wrong_one_is_named")
{
    const auto found = parse_cryptomattes(kBlenderHeader, "shot.0001.exr");
    REQUIRE(found.size() == 1);
    CHECK(choose_cryptomatte(found, "CryptoObject", "f").name == "ViewLayer.CryptoObject");
    CHECK(found[0].manifest.at("hero_sphere") == 0x6bb4880bu);
    CHECK_THROWS_WITH_AS(choose_cryptomatte(found, "CryptoMaterial", "shot.0001.exr"),
                         doctest::Contains("it has ViewLayer.CryptoObject"), Error);
    auto broken = [&](const std::string& field, const std::string& value) {
        auto h = kBlenderHeader;
        for (auto& [k, v] : h)
            if (k == "cryptomatte/542cafa/" + field)
                v = value;
        return h;
    };
    CHECK_THROWS_WITH_AS(parse_cryptomattes(broken("name", ""), "a.exr"),
                         doctest::Contains("a.exr: cryptomatte/542cafa/name is missing"), Error);
    CHECK_THROWS_WITH_AS(parse_cryptomattes(broken("hash", "md5"), "a.exr"), doctest::Contains("only MurmurHash3_32"),
                         Error);
    CHECK_THROWS_WITH_AS(parse_cryptomattes(broken("conversion", "none"), "a.exr"),
                         doctest::Contains("only uint32_to_float32"), Error);
    CHECK_THROWS_WITH_AS(parse_cryptomattes(broken("manifest", R"({"hero_sphere":"6bb4880c"})"), "a.exr"),
                         doctest::Contains("does not match the names"), Error);
    CHECK_THROWS_WITH_AS(parse_cryptomattes(broken("manifest", R"({"hero_sphere": 12})"), "a.exr"),
                         doctest::Contains("not a JSON object of names"), Error);
    CHECK_THROWS_WITH_AS(parse_cryptomattes(broken("manifest", R"({"a":"zz"})"), "a.exr"),
                         doctest::Contains("not 8 hex digits"), Error);
    // JSON escapes in a name: "caf\u00e9" is café in UTF-8.
    const std::string cafe = "caf\xc3\xa9";
    char hex[9];
    std::snprintf(hex, sizeof hex, "%08x", murmur3_32(cafe));
    const auto escaped = parse_cryptomattes(broken("manifest", std::string(R"({"caf\u00e9":")") + hex + "\"}"), "a.exr");
    CHECK(escaped[0].manifest.count(cafe) == 1);
}

TEST_CASE("rank_channels_are_found_in_either_case_and_an_incomplete_layer_is_refused")
{
    const auto h = parse_cryptomattes(kBlenderHeader, "f")[0];
    const std::vector<std::string> blender = {"ViewLayer.Combined.R", "ViewLayer.CryptoObject00.r",
                                              "ViewLayer.CryptoObject00.g", "ViewLayer.CryptoObject00.b",
                                              "ViewLayer.CryptoObject00.a", "ViewLayer.CryptoObject01.R",
                                              "ViewLayer.CryptoObject01.G", "ViewLayer.CryptoObject01.B",
                                              "ViewLayer.CryptoObject01.A"};
    const auto ranks = rank_channels(h, blender, "f");
    REQUIRE(ranks.size() == 8);
    CHECK(ranks[0] == "ViewLayer.CryptoObject00.r");
    CHECK(ranks[7] == "ViewLayer.CryptoObject01.A");
    auto missing = blender;
    missing.pop_back();
    CHECK_THROWS_WITH_AS(rank_channels(h, missing, "f.exr"), doctest::Contains("CryptoObject01 lacks"), Error);
    CHECK_THROWS_WITH_AS(rank_channels(h, {"R", "G"}, "f.exr"), doctest::Contains("are not in the file"), Error);
}

TEST_CASE("wildcards_select_names_and_a_plain_name_needs_no_manifest")
{
    CHECK(wildcard_match("hero*", "hero_sphere"));
    CHECK(wildcard_match("*sphere", "hero_sphere"));
    CHECK(wildcard_match("h?ro*e", "hero_sphere"));
    CHECK(wildcard_match("*", ""));
    CHECK_FALSE(wildcard_match("hero", "hero_sphere"));
    CHECK_FALSE(wildcard_match("*cyl", "prop_cylinder"));
    const auto h = parse_cryptomattes(kBlenderHeader, "f")[0];
    bool matched = false;
    CHECK(ids_for(h, "*", &matched).size() == 2);
    CHECK(ids_for(h, "villain*", &matched).empty());
    CHECK_FALSE(matched);
    CryptomatteHeader no_manifest = h;
    no_manifest.manifest.clear();
    const auto ids = ids_for(no_manifest, "hero_sphere", &matched);
    REQUIRE(ids.size() == 1);
    CHECK(ids[0] == id_from_hash(0x6bb4880bu));
    CHECK(matched);
}

TEST_CASE("a_matte_sums_the_coverage_of_its_ids_over_the_ranks")
{
    const float a = id_from_hash(murmur3_32("a")), b = id_from_hash(murmur3_32("b"));
    std::vector<image::Plane> ranks(4, image::Plane(3, 1));
    // site 0: all a; site 1: a 0.25 (rank 1) under b 0.75; site 2: b only
    const float id0[] = {a, b, b}, c0[] = {1.f, 0.75f, 1.f}, id1[] = {0.f, a, 0.f}, c1[] = {0.f, 0.25f, 0.f};
    for (int x = 0; x < 3; ++x) {
        ranks[0].at(x, 0) = id0[x], ranks[1].at(x, 0) = c0[x], ranks[2].at(x, 0) = id1[x], ranks[3].at(x, 0) = c1[x];
    }
    const image::Plane m = matte(ranks, {a});
    CHECK(m.at(0, 0) == 1.f);
    CHECK(m.at(1, 0) == 0.25f);
    CHECK(m.at(2, 0) == 0.f);
    CHECK(matte(ranks, {a, b}).at(1, 0) == 1.f);
}

TEST_CASE("map_lines_name_the_parameter_the_channel_and_the_limits_and_are_checked")
{
    std::vector<config::Diagnostic> errors;
    auto params = read("map waterAmount, ctrl.R, 0.5, 4\n"
                       "map epsilonS, Z, 0.004, 0, 2, 30\n"
                       "object lambda, hero*, 0.3, prop_cylinder, 1\n"
                       "matte glueAmount, alpha2.A, 0.6\n",
                       errors);
    REQUIRE_MESSAGE(errors.empty(), all(errors));
    const Direction d = direction_of(params);
    REQUIRE(d.maps.size() == 2);  // (in the table's order)
    CHECK(d.maps[1].param == "waterAmount");
    CHECK(d.maps[1].source.channel == "ctrl.R");
    CHECK(d.maps[1].lo == 0.5f);
    CHECK(d.maps[1].hi == 4.f);
    CHECK(d.maps[0].param == "epsilonS");
    CHECK(d.maps[0].from == 2.f);
    CHECK(d.maps[0].to == 30.f);
    REQUIRE(d.overrides.size() == 3);
    CHECK(d.uses_cryptomatte());
    CHECK(d.params() == std::vector<std::string>{"epsilonS", "lambda", "waterAmount", "glueAmount"});
    CHECK(d.channels().size() == 3);  // ctrl.R, Z, alpha2.A

    for (auto [line, message] : std::vector<std::pair<std::string, std::string>>{
             {"map q2, ctrl.R, 0.1, 0.2", "q2 takes no value per site"},
             {"map waterAmount, ctrl.R, 0.5, 40", "hi 40: 40 is outside [0, 10]"},
             {"map waterAmount, ctrl.R, 0.5", "expected a channel, lo and hi"},
             {"map waterAmount, ctrl.#.exr:, 0.5, 4", "is not a channel"},
             {"map waterAmount, Z, 0.5, 4, 3, 3", "must differ"},
             {"object waterAmount, hero*", "expected pairs"},
             {"matte lambda, alpha2.A, 0", "0 is outside (0, 10]"}}) {
        std::vector<config::Diagnostic> e;
        read(line + "\n", e);
        CHECK_MESSAGE(all(e).find(message) != std::string::npos, line, " -> ", all(e));
    }
}

TEST_CASE("resolve_is_exact_at_the_ends_and_blends_by_coverage")
{
    std::vector<config::Diagnostic> errors;
    auto params = read("map epsilonS, ctrl.R, 0.001, 0.009\nmatte epsilonS, m.A, 0.02\n", errors);
    REQUIRE(errors.empty());
    const Direction d = direction_of(params);
    FrameMattes frame;
    image::Plane c(4, 1), m(4, 1);
    const float values[] = {0.f, 1.f, 0.5f, 1.f}, cover[] = {0.f, 0.f, 0.f, 0.5f};
    for (int x = 0; x < 4; ++x)
        c.at(x, 0) = values[x], m.at(x, 0) = cover[x];
    frame.channels[{"", "ctrl.R"}] = c;
    frame.channels[{"", "m.A"}] = m;
    const auto planes = resolve(d, params, frame, 4, 1);
    const image::Plane& e = planes.values.at("epsilonS");
    CHECK(e.at(0, 0) == 0.001f);  // lo at 0, exactly
    CHECK(e.at(1, 0) == 0.009f);  // hi at 1, exactly
    CHECK(e.at(2, 0) == doctest::Approx(0.005f));
    CHECK(e.at(3, 0) == doctest::Approx(0.5f * 0.009f + 0.5f * 0.02f));
}

TEST_CASE("a_channel_is_found_by_its_last_parts_and_an_ambiguous_one_is_refused")
{
    const std::vector<std::string> channels = {"R", "ViewLayer.Depth.Z", "ViewLayer.Vector.Z", "ctrl.R"};
    CHECK(find_channel("Depth.Z", channels, "f") == "ViewLayer.Depth.Z");
    CHECK(find_channel("ctrl.R", channels, "f") == "ctrl.R");
    CHECK_THROWS_WITH_AS(find_channel("Z", channels, "f.exr"), doctest::Contains("could be any of"), Error);
    CHECK_THROWS_WITH_AS(find_channel("water", channels, "f.exr"),
                         doctest::Contains("f.exr: no channel 'water'"), Error);
}
