"""Real Blender output (tests/blender/scene.py, rendered here headless with Cycles on the
CPU): a multilayer EXR whose colour is ViewLayer.Combined, without chromaticities."""

import numpy as np
import pytest

from conftest import render_blender, read_image, run, write_image


@pytest.fixture(scope="module")
def blender_shot(tmp_path_factory):
    return render_blender(tmp_path_factory.mktemp("blender"), 3)


def test_a_blender_frame_is_read_from_its_combined_layer_in_linear_rec709(blender_shot, tmp):
    rc, out, err = run(blender_shot / "shot.#.exr", "-o", tmp / "o.#.exr", "--frames", "2",
                       "--set", "stepsPerFrame=2", "--set", "outputDataType=float")
    assert rc == 0, err
    assert "input layer: ViewLayer.Combined" in err
    assert "colour: Linear Rec.709 (sRGB) (an EXR without chromaticities" in err
    px, spec = read_image(str(tmp / "o.0002.exr"))
    # the blue sphere came through as blue ink (not grey from the first channel)
    sphere = px[..., 3] > 0.2
    assert sphere.sum() > 50
    over_white = px[..., :3] + (1 - px[..., 3:4])
    assert over_white[sphere][:, 2].mean() > over_white[sphere][:, 0].mean() + 0.05
    # tagged with what it is written in: ACEScg's primaries, read back as such
    assert list(np.round(spec.getattribute("chromaticities"), 3)[:2]) == [0.713, 0.293]
    rc, out, err = run(tmp / "o.0002.exr", "-o", tmp / "again.#.exr", "--set", "simStepExit=1")
    assert rc == 0 and "colour: ACEScg (the file's chromaticities: ACEScg (AP1))" in err, err


def test_a_file_of_several_colour_layers_and_no_beauty_is_refused_listing_them(tmp):
    img = np.zeros((8, 8, 8), np.float32)
    write_image(str(tmp / "layers.exr"), img, dtype="half",
                channels=["diffuse.R", "diffuse.G", "diffuse.B", "diffuse.A", "spec.R", "spec.G", "spec.B", "spec.A"])
    rc, _, err = run(tmp / "layers.exr", "-o", tmp / "o.exr")
    assert rc == 65 and "several colour layers: diffuse, spec (choose one with inputLayer)" in err, err
    write_image(str(tmp / "data.exr"), np.zeros((8, 8, 3), np.float32), dtype="half", channels=["Z", "u", "v"])
    rc, _, err = run(tmp / "data.exr", "-o", tmp / "o.exr")
    assert rc == 65 and "has no colour channels R, G, B (channels: Z, u, v)" in err, err


def test_values_above_one_are_clipped_with_a_warning_counting_them(tmp):
    img = np.zeros((8, 8, 4), np.float32)
    img[..., :3] = 0.5
    img[2:4, 2:4, :3] = 4.0  # a highlight
    img[..., 3] = 1
    write_image(str(tmp / "hot.exr"), img, dtype="float")
    rc, _, err = run(tmp / "hot.exr", "-o", tmp / "o.exr", "--set", "simStepExit=1")
    assert rc == 0 and "hot.exr: 12 colour values above 1 (brighter than the paper) are clipped" in err, err
