// The parameter table and the thesis config-file syntax (4.2.2).

#include "common/error.h"
#include "config/param_set.h"
#include "test_files.h"

#include <doctest/doctest.h>

#include <OpenImageIO/strutil.h>

#include <set>

using namespace inkplay;
using namespace inkplay::config;

namespace {
std::vector<Diagnostic> read(const std::string& path, ParamSet& params)
{
    std::vector<Diagnostic> errors;
    read_config_file(path, params, errors);
    return errors;
}
bool has_line(const std::vector<Diagnostic>& errors, const std::string& text)
{
    for (const auto& d : errors)
        if (d.str().find(text) != std::string::npos)
            return true;
    return false;
}
}  // namespace

TEST_CASE("names_ignore_case_spaces_tabs_and_underscores")
{
    for (const char* spelling : {"tiff_in", "TIFF_IN", "TIFFin", "TiffIn", "tiff in", "TIFF in", "tiff\tin"})
        CHECK(find_param(spelling) == find_param("tiff_in"));
    for (const char* spelling : {"q_2", "Q_2", "Q2", "q2", "q 2", "Q 2"})
        CHECK(find_param(spelling) == find_param("q2"));
    CHECK(find_param("tiff_in") != nullptr);
    CHECK(find_param("no such thing") == nullptr);
}

TEST_CASE("the_table_holds_every_parameter_of_the_thesis_and_the_model")
{
    for (const char* name :
         {"tiff_in", "tiff_out", "compression", "omega", "rho0", "pi", "lambda", "baseMask", "alpha", "k1", "k2",
          "k3", "k4", "k5", "pinningKappa", "q1", "q2", "q3", "theta", "epsilonS", "epsilonB", "gamma", "varsigma",
          "eta", "mu", "xi", "speedScale", "pfBackDistribution", "initialVelocity", "simStepExit", "stepsPerFrame",
          "seed", "grainTexture", "alumTexture", "pinningTexture", "alphaFromImage", "maskingColourRGB",
          "invertAlpha", "inputColorSpace", "outputColorSpace", "waterAmount", "glueAmount"})
        CHECK_MESSAGE(find_param(name) != nullptr, name);
    CHECK(find_param("initialVelocity")->arity == 2);
    CHECK(find_param("maskingColourRGB")->arity == 3);
}

TEST_CASE("every_default_passes_its_own_validation_and_names_are_unique")
{
    std::set<std::string> names;
    for (const ParamDef& def : param_table()) {
        CHECK_MESSAGE(names.insert(normalize_key(def.name)).second, def.name);
        CHECK_MESSAGE(!def.description.empty(), def.name);
        if (def.default_value.empty())
            continue;
        std::vector<std::string> values;
        if (def.type == ParamType::text)
            values = {def.default_value};
        else
            for (auto v : OIIO::Strutil::splitsv(def.default_value, ","))
                values.emplace_back(OIIO::Strutil::strip(v));
        CHECK_MESSAGE(!validate(def, values), def.name);
    }
}

TEST_CASE("zip_compression_takes_a_deflate_level_other_choices_do_not")
{
    const ParamDef* compression = find_param("compression");
    REQUIRE(compression);
    for (const char* ok : {"zip", "zip:1", "zip:9", "zips:3", "lzw", "ZIP:2"})
        CHECK_MESSAGE(!validate(*compression, {ok}), ok);
    for (const char* bad : {"zip:0", "zip:10", "zip:", "zip:a", "lzw:3", "piz:3", ":3", "zip:3:3"})
        CHECK_MESSAGE(validate(*compression, {bad}), bad);
    CHECK(describe_range(*compression).find("|zip[:1-9]|") != std::string::npos);
    const ParamDef* data_type = find_param("outputDataType");
    REQUIRE(data_type);
    CHECK(validate(*data_type, {"half:3"}));
}

TEST_CASE("a_thesis_config_file_parses")
{
    test::TempDir dir;
    const std::string path = dir.write("config.txt", "# This is an example config file\n"
                                                     "'Specify the image to load:\n"
                                                     "tiff_in, subfolder/image_00.tif\n"
                                                     "\n"
                                                     "/ slash comment\n* star\n| bar\n! bang\n"
                                                     "OMEGA; 0.75\r\n"
                                                     "speed Scale, 1.85\n"
                                                     "initialVelocity, 0.05; -0.3\n"
                                                     "   simStepExit, 200\n"
                                                     "alpha from image, yes\n");
    ParamSet params;
    CHECK(read(path, params).empty());
    CHECK(params.text("tiff_in") == "subfolder/image_00.tif");
    CHECK(params.path("tiff_in") == dir / "subfolder/image_00.tif");
    CHECK(params.real("omega") == 0.75);
    CHECK(params.real("speedScale") == 1.85);
    CHECK(params.reals("initialVelocity") == std::vector<double>{0.05, -0.3});
    CHECK(params.integer("simStepExit") == 200);
    CHECK(params.boolean("alphaFromImage"));
    CHECK(params.origin("omega") == path + ":9");
    CHECK(params.origin("q1") == "default");
}

TEST_CASE("every_error_is_reported_in_one_pass_with_file_and_line")
{
    test::TempDir dir;
    const std::string path = dir.write("bad.txt", "omgea, 0.7\n"                // 1 unknown key
                                                  "initialVelocity, 0.1\n"      // 2 wrong arity
                                                  "k1, lots\n"                  // 3 wrong type
                                                  "omega, 2.5\n"                // 4 out of range
                                                  "seed, 4\n"                   // 5
                                                  "SEED, 5\n"                   // 6 duplicate
                                                  "compression, fancy\n"        // 7 unknown choice
                                                  "stepsPerFrame, 1.5\n");      // 8 not whole
    ParamSet params;
    const auto errors = read(path, params);
    CHECK(errors.size() == 7);
    CHECK(has_line(errors, path + ":1: omgea: unknown parameter; did you mean 'omega'?"));
    CHECK(has_line(errors, path + ":2: initialVelocity: expected 2 values, found 1"));
    CHECK(has_line(errors, path + ":3: k1: 'lots' is not a number"));
    CHECK(has_line(errors, path + ":4: omega: 2.5 is outside (0, 2): LBGK relaxation is stable only inside (0, 2)"));
    CHECK(has_line(errors, path + ":6: seed: set twice: lines 5 and 6"));
    CHECK(has_line(errors, path + ":7: compression: 'fancy' is not one of"));
    CHECK(has_line(errors, path + ":8: stepsPerFrame: '1.5' is not a whole number"));
    try {
        throw_if_errors(errors);
        FAIL("no error thrown");
    } catch (const Error& e) {
        CHECK(e.kind() == ErrorKind::config);
        CHECK(std::string(e.what()).find(path + ":4: omega") != std::string::npos);
    }
}

TEST_CASE("an_unreadable_file_is_named")
{
    ParamSet params;
    const auto errors = read("/nonexistent/config.txt", params);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].str() == "/nonexistent/config.txt: cannot read: No such file or directory");
}

TEST_CASE("set_overrides_win_over_the_file_and_are_validated")
{
    test::TempDir dir;
    ParamSet params;
    CHECK(read(dir.write("c.txt", "omega, 0.75\n"), params).empty());
    std::vector<Diagnostic> errors;
    apply_override("omega=1.1", params, errors);
    apply_override("initialVelocity=0.1,0.2", params, errors);
    CHECK(errors.empty());
    CHECK(params.real("omega") == 1.1);
    CHECK(params.origin("omega") == "--set");
    CHECK(params.reals("initialVelocity") == std::vector<double>{0.1, 0.2});
    apply_override("omega=0", params, errors);
    apply_override("omega", params, errors);
    apply_override("nonsense=1", params, errors);
    REQUIRE(errors.size() == 3);
    CHECK(errors[0].str() == "--set: omega: 0 is outside (0, 2): LBGK relaxation is stable only inside (0, 2); "
                             "viscosity (1/omega - 1/2)/3");
    CHECK(errors[1].str() == "--set: omega: expected key=value");
    CHECK(errors[2].str().find("--set: nonsense: unknown parameter") == 0);
    CHECK(params.real("omega") == 1.1);  // a rejected value changes nothing
}

TEST_CASE("unset_optional_parameters_are_absent")
{
    ParamSet params;
    CHECK_FALSE(params.has("maskingColourRGB"));
    std::vector<Diagnostic> errors;
    apply_override("maskingColourRGB=255,0,255", params, errors);
    CHECK(errors.empty());
    CHECK(params.has("maskingColourRGB"));
    apply_override("maskingColourRGB=256,0,255", params, errors);
    CHECK(errors.size() == 1);
}
