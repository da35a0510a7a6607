// Checkpoints and the layout of the constituents (sim/channels.h): a palette's shot
// that accumulates carries no alpha pigment; a checkpoint of the layout before (an
// earlier InkPlay's, which carried it) is refused with a message that says why.

#include "app/ink_params.h"
#include "app/shot.h"
#include "app/shot_checkpoint.h"
#include "common/error.h"
#include "config/param_set.h"
#include "io/checkpoint.h"
#include "test_files.h"

#include <doctest/doctest.h>

#include <string>

using namespace inkplay;

namespace {

config::ParamSet palette_shot(const std::string& temporal)
{
    return config::resolve_params("", {"pigments=french-ultramarine, burnt-umber, hansa-yellow",
                                       "temporal=" + temporal});
}

/// A checkpoint of a 6x4 state in `channels`, with `params` as its shot's.
io::LoadedCheckpoint checkpoint_of(const test::TempDir& dir, sim::Channels channels, const config::ParamSet& params)
{
    sim::State st(6, 4, channels);
    st.layer_washes();
    if (params.text("temporal") == "follow")
        st.carry_along();
    io::CheckpointInfo info;
    info.params = app::state_parameters(params);
    info.input = "in.%04d.exr 1";
    const std::string path = dir / "shot.checkpoint.exr";
    io::write_checkpoint(path, st, info);
    auto [state, read] = io::read_checkpoint(path);
    return {path, std::move(state), std::move(read)};
}

}  // namespace

TEST_CASE("a_palette_shot_carries_the_alpha_pigment_only_where_it_follows")
{
    CHECK(app::channels(palette_shot("accumulate")) == sim::Channels{3, false});
    CHECK(app::channels(palette_shot("follow")) == sim::Channels{3, true});
    // The thesis ink reads it (its render), and so does follow's refresh.
    CHECK(app::channels(config::resolve_params("", {"pigments=none"})) == sim::Channels{3, true});
    CHECK(sim::Channels{3, false}.count() == 4);
    CHECK(sim::Channels{3, false}.alpha() == -1);
}

TEST_CASE("a_checkpoint_keeps_the_layout_and_one_of_the_earlier_palette_layout_is_refused")
{
    const test::TempDir dir;
    for (const char* temporal : {"accumulate", "follow"}) {
        CAPTURE(temporal);
        const config::ParamSet params = palette_shot(temporal);
        io::LoadedCheckpoint same = checkpoint_of(dir, app::channels(params), params);
        CHECK(same.state.channels == app::channels(params));  // read back as written
        const app::Shot resumed(params, std::move(same), "in.%04d.exr 1");
        CHECK(resumed.width() == 6);
    }
    // Written by an earlier InkPlay: the palette's accumulating shot with the alpha pigment.
    const config::ParamSet params = palette_shot("accumulate");
    io::LoadedCheckpoint earlier = checkpoint_of(dir, sim::Channels{3, true}, params);
    CHECK(earlier.state.channels == sim::Channels{3, true});
    CHECK_THROWS_WITH_AS(app::Shot(params, std::move(earlier), "in.%04d.exr 1"),
                         doctest::Contains("carried the alpha pigment): run it again without --resume"), Error);
}
