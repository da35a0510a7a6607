"""Reading and writing: EXR and TIFF layouts, compression, alpha, AOVs, colour."""
import subprocess

import numpy as np
import OpenImageIO as oiio

from conftest import SOURCE, read_image, run, stroke_rgba, temp_files, write_image


def test_exr_output_is_premultiplied_rgba_with_named_aov_layers_and_the_compression_asked(tmp):
    write_image(str(tmp / "in.exr"), stroke_rgba(), dtype="float", premultiply=True)
    rc, _, err = run(tmp / "in.exr", "-o", tmp / "out.#.exr", "--set", "simStepExit=5", "--set", "compression=piz",
                     "--aov", "water,velocity,fixture,kappa")
    assert rc == 0, err
    px, spec = read_image(str(tmp / "out.0005.exr"))
    names = list(spec.channelnames)
    assert names[:4] == ["R", "G", "B", "A"]
    for layer in ("water.Y", "velocity.x", "velocity.y", "fixture.dye-cyan", "kappa.Y"):
        assert layer in names
    assert spec.get_string_attribute("compression") == "piz"
    assert spec.format == "half"
    a = px[..., 3]
    assert np.all(px[..., :3] <= a[..., None] + 1e-3)  # premultiplied: colour within alpha
    assert np.all(px[a == 0][:, :3] == 0)
    water = px[..., names.index("water.Y")]
    assert water.max() > 0.1 and water[0, 0] == 0


def test_an_8bit_srgb_tiff_gives_exactly_byte_over_255(tmp):
    # A full-frame, uniform stamp neither flows nor dilutes: the ink must come back
    # as the very bytes that went in (thesis eq. 5-6, no colour conversion).
    img = np.zeros((16, 16, 4), np.float32)
    img[..., 0], img[..., 1], img[..., 2], img[..., 3] = 37 / 255, 128 / 255, 201 / 255, 1
    write_image(str(tmp / "flat.tif"), img)
    rc, _, err = run(tmp / "flat.tif", "-o", tmp / "o.#.tif", "--set", "simStepExit=1", "--set", "pinningKappa=1")
    assert rc == 0, err
    # The ink layer (unassociated colour and alpha, read back premultiplied) over white.
    inp = oiio.ImageInput.open(str(tmp / "o.0001.tif"))
    raw = inp.read_image(oiio.UINT8).astype(int)
    over_white = raw[8, 8, :3] + (255 - raw[8, 8, 3])
    assert np.all(np.abs(over_white - [37, 128, 201]) <= 1), raw[8, 8]


def test_acescg_exr_and_the_same_colour_as_srgb_tiff_give_the_same_ink(tmp):
    srgb = stroke_rgba(rgb=(0.30, 0.36, 0.55))
    srgb[..., 3] = srgb[..., 3] > 0.5  # hard edges: association cannot differ
    srgb[..., :3] *= srgb[..., 3:4]
    write_image(str(tmp / "a.tif"), srgb, dtype="float")
    # An ACEScg EXR says so with its chromaticities (without them OpenEXR means Rec.709).
    subprocess.run(["oiiotool", "--colorconfig", SOURCE + "/ocio/config.ocio", str(tmp / "a.tif"),
                    "--colorconvert", "sRGB - Texture", "ACEScg", "--attrib:type=float[8]", "chromaticities",
                    "0.713,0.293,0.165,0.830,0.128,0.044,0.32168,0.33767", "-d", "float",
                    "-o", str(tmp / "a.exr")], check=True)
    for name in ("a.tif", "a.exr"):
        rc, _, err = run(tmp / name, "-o", tmp / (name + ".#.exr"), "--set", "simStepExit=6",
                         "--set", "outputDataType=float")
        assert rc == 0, err
    from_tif = read_image(str(tmp / "a.tif.0006.exr"))[0]
    from_exr = read_image(str(tmp / "a.exr.0006.exr"))[0]
    assert np.abs(from_tif - from_exr).max() < 2e-3


def test_exr_layers_parts_and_data_windows_are_read(tmp):
    base = stroke_rgba()
    # A layer chosen by name, next to a decoy RGBA.
    decoy = np.zeros_like(base)
    both = np.concatenate([decoy, base], axis=2)
    write_image(str(tmp / "layers.exr"), both, dtype="half",
                channels=["R", "G", "B", "A", "diffuse.R", "diffuse.G", "diffuse.B", "diffuse.A"])
    rc, _, err = run(tmp / "layers.exr", "-o", tmp / "l.#.exr", "--set", "simStepExit=2", "--set",
                     "inputLayer=diffuse")
    assert rc == 0, err
    assert read_image(str(tmp / "l.0002.exr"))[0][..., 3].max() > 0.5
    # A second part.
    subprocess.run(["oiiotool", str(tmp / "layers.exr"), "--ch", "R,G,B,A", str(tmp / "layers.exr"),
                    "--ch", "R=diffuse.R,G=diffuse.G,B=diffuse.B,A=diffuse.A", "--siappend",
                    "-o", str(tmp / "parts.exr")], check=True)
    rc, _, err = run(tmp / "parts.exr", "-o", tmp / "p.#.exr", "--set", "simStepExit=2", "--set", "inputPart=1")
    assert rc == 0, err
    assert read_image(str(tmp / "p.0002.exr"))[0][..., 3].max() > 0.5
    rc, _, err = run(tmp / "parts.exr", "-o", tmp / "q.#.exr", "--set", "simStepExit=2", "--set", "inputPart=5")
    assert rc == 65 and "parts.exr: has no part 5" in err
    # A data window inside a larger display window: the frame is the display window.
    subprocess.run(["oiiotool", str(tmp / "layers.exr"), "--ch", "R=diffuse.R,G=diffuse.G,B=diffuse.B,A=diffuse.A",
                    "--crop", "30x24+9+8", "--fullsize", "48x40+0+0", "-o", str(tmp / "window.exr")], check=True)
    rc, _, err = run(tmp / "window.exr", "-o", tmp / "w.#.exr", "--set", "simStepExit=2")
    assert rc == 0, err
    px, spec = read_image(str(tmp / "w.0002.exr"))
    assert (spec.width, spec.height) == (48, 40)
    assert px[18, 20, 3] > 0.5


def test_tiff_variants_are_read(tmp):
    for i, (dtype, comp, unassoc) in enumerate([("uint8", "lzw", True), ("uint16", "zip", False),
                                                ("float", "none", True), ("uint8", "zip", False)]):
        name = "variant_%s.tif" % "abcd"[i]
        write_image(str(tmp / name), stroke_rgba(), dtype=dtype, compression=comp, unassociated=unassoc,
                    premultiply=not unassoc)
        rc, _, err = run(tmp / name, "-o", tmp / (name + ".#.tif"), "--set", "simStepExit=2")
        assert rc == 0, (name, err)
        px, _ = read_image(str(tmp / (name + ".0002.tif")))
        assert px[18, 20, 3] > 0.5, name
    # RGB without alpha, with the thesis' alpha rules
    rgb = stroke_rgba()[..., :3]
    write_image(str(tmp / "rgb.tif"), rgb)
    rc, _, err = run(tmp / "rgb.tif", "-o", tmp / "rgb.#.tif", "--set", "simStepExit=2", "--set", "alphaFromImage=1")
    assert rc == 0, err
    px, _ = read_image(str(tmp / "rgb.0002.tif"))
    assert px[18, 20, 3] > 0.3 and px[2, 2, 3] == 0
    rc, _, err = run(tmp / "rgb.tif", "-o", tmp / "mask.#.tif", "--set", "simStepExit=2", "--set",
                     "maskingColourRGB=0,0,0", "--set", "invertAlpha=1")
    assert rc == 0, err
    px, _ = read_image(str(tmp / "mask.0002.tif"))
    assert px[18, 20, 3] == 0 and px[2, 2, 3] > 0.5  # inverted: only the black background inks


def test_compression_names_are_validated_not_silently_zip(tmp):
    write_image(str(tmp / "s.tif"), stroke_rgba())
    rc, _, err = run(tmp / "s.tif", "-o", tmp / "o.#.tif", "--set", "compression=piz", "--set", "simStepExit=2")
    assert rc == 78 and "compression 'piz' is not available" in err
    rc, _, err = run(tmp / "s.tif", "-o", tmp / "o.#.exr", "--set", "compression=bogus")
    assert rc == 78 and "compression" in err
    for comp in ("lzw", "zip", "none"):
        rc, _, err = run(tmp / "s.tif", "-o", tmp / ("c_" + comp + ".#.tif"), "--set", "compression=" + comp,
                         "--set", "simStepExit=1")
        assert rc == 0, err
        assert read_image(str(tmp / ("c_" + comp + ".0001.tif")))[1].get_string_attribute("compression") == comp
    for comp in ("zips", "dwaa", "dwab", "none"):
        rc, _, err = run(tmp / "s.tif", "-o", tmp / ("e_" + comp + ".#.exr"), "--set", "compression=" + comp,
                         "--set", "simStepExit=1")
        assert rc == 0, err
        assert read_image(str(tmp / ("e_" + comp + ".0001.exr")))[1].get_string_attribute("compression") == comp
    rc, _, err = run(tmp / "s.tif", "-o", tmp / "z.#.exr", "--set", "compression=zip:0", "--set", "simStepExit=1")
    assert rc == 78 and "compression: 'zip:0' is not one of" in err and "zip[:1-9]" in err
    for level in ("1", "9"):  # a deflate level, and the default's
        rc, _, err = run(tmp / "s.tif", "-o", tmp / ("z" + level + ".#.exr"), "--set", "compression=zip:" + level,
                         "--set", "simStepExit=1")
        assert rc == 0, err
    rc, _, err = run(tmp / "s.tif", "-o", tmp / "auto.#.exr", "--set", "simStepExit=1")
    assert rc == 0, err
    px = {name: read_image(str(tmp / (name + ".0001.exr"))) for name in ("z1", "z9", "auto")}
    assert all(spec.get_string_attribute("compression") == "zip" for _, spec in px.values())
    assert (px["z1"][0] == px["z9"][0]).all() and (px["auto"][0] == px["z9"][0]).all()
