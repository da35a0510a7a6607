"""The `inkplay` Python module (plugins/python): a shot driven from Python gives the
CLI's frames bit for bit; maps come back as NumPy arrays (views where they can be);
checkpoints round-trip; errors are exceptions with the CLI's messages."""
import os
import re
import subprocess
import sys

import numpy as np
import OpenImageIO as oiio
import pytest

from conftest import SOURCE, read_image, render_blender, run, stroke_rgba, write_image

sys.path.insert(0, os.environ.get("INKPLAY_PYTHON_DIR", os.path.join(SOURCE, "build", "python")))
import inkplay  # noqa: E402

SETTINGS = dict(stepsPerFrame=3, outputDataType="float")


def shot(folder, n=4, w=64, h=48):
    paths = []
    for i in range(1, n + 1):
        paths.append(write_image(str(folder / ("s.%04d.tif" % i)), stroke_rgba(w=w, h=h, cx=10 + 8 * i, cy=24, r=6)))
    return paths


def as_float(path):
    """The file's pixels as stored (straight colour), in OIIO's own conversion to float."""
    return read_image(path)[0]


def test_a_shot_driven_from_python_matches_the_cli_bit_for_bit(tmp):
    paths = shot(tmp)
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "cli.#.exr", "--set", "stepsPerFrame=3", "--set",
                     "outputDataType=float", "-q")
    assert rc == 0, err
    sim = inkplay.Simulation(64, 48, paper_dir=str(tmp), **SETTINGS)
    for i, path in enumerate(paths, start=1):
        if i % 2:
            sim.deposit(as_float(path))  # a NumPy array in the working space (8-bit sRGB: byte/255)
        else:
            sim.deposit_file(path)  # or exactly the CLI's reading
        sim.step()
        sim.write(str(tmp / ("py.%04d.exr" % i)))
    assert sim.step_count == 12
    for i in range(1, 5):
        cli, _ = read_image(str(tmp / ("cli.%04d.exr" % i)))
        py, _ = read_image(str(tmp / ("py.%04d.exr" % i)))
        assert np.array_equal(cli, py), i
    assert cli[..., 3].max() > 0.1  # there is ink to compare


def test_a_moving_shot_driven_from_python_is_carried_as_the_cli_carries_it(tmp):
    """temporal follow: deposit_file reads each frame's motion vectors, deposit takes them as
    an array, and the shot carries its paper and ink by them before the deposit
    (app::Shot::carry_to), as the CLI does."""
    w, h, speed = 64, 40, 3.0
    vectors = np.zeros((h, w, 2), np.float32)
    vectors[..., 0] = -speed  # backward, y down: everything came from the left
    for n in range(1, 5):
        rgba = stroke_rgba(w=w, h=h, cx=16 + speed * (n - 1), cy=20, r=7)
        write_image(str(tmp / ("pan.%04d.exr" % n)), np.concatenate([rgba, vectors], -1), dtype="float",
                    channels=["R", "G", "B", "A", "mv.x", "mv.y"], premultiply=True)
        write_image(str(tmp / ("rgba.%04d.exr" % n)), rgba, dtype="float", premultiply=True)
    follow = dict(temporal="follow", motionVectors="custom", motionLayer="mv", motionX="x", motionY="y",
                  motionDirection="backward", motionYAxis="down", stepsPerFrame=20, outputDataType="float")
    args = []
    for k, v in follow.items():
        args += ["--set", "%s=%s" % (k, v)]
    rc, _, err = run(tmp / "pan.#.exr", "-o", tmp / "cli.#.exr", "--aov", "grain", "-q", *args)
    assert rc == 0, err
    sim = inkplay.Simulation(w, h, paper_dir=str(tmp), **follow)
    for n in range(1, 5):
        if n % 2:
            sim.deposit_file(str(tmp / ("pan.%04d.exr" % n)))
        else:
            sim.deposit(oiio.ImageBuf(str(tmp / ("rgba.%04d.exr" % n))), motion=vectors)
        sim.step()
        sim.write(str(tmp / ("py.%04d.exr" % n)), aovs=["grain"])
    for n in range(1, 5):
        cli, spec = read_image(str(tmp / ("cli.%04d.exr" % n)))
        py, _ = read_image(str(tmp / ("py.%04d.exr" % n)))
        assert np.array_equal(cli, py), n
    grain = list(spec.channelnames).index("grain.Y")
    first, _ = read_image(str(tmp / "cli.0001.exr"))
    assert not np.array_equal(first[..., grain], cli[..., grain])  # the paper moved: there was a carry
    still = inkplay.Simulation(w, h, paper_dir=str(tmp), stepsPerFrame=2)
    with pytest.raises(inkplay.Error, match="temporal follow"):  # never ignored in silence
        still.deposit(oiio.ImageBuf(str(tmp / "rgba.0001.exr")), motion=vectors)
    with pytest.raises(inkplay.Error, match=r"shape \(40, 64, 2\)"):
        sim.deposit(oiio.ImageBuf(str(tmp / "rgba.0001.exr")), motion=vectors[:, :10])


def test_a_blender_shot_in_follow_driven_from_python_gives_the_clis_frames(tmp):
    """The real client: Cycles' frames with their Vector pass (a sphere crossing and
    rising, the camera panning), carried in follow from Python exactly as the CLI does."""
    shot = render_blender(tmp / "blender", 4, "--pan", "2", "--rise", "1.5")
    follow = dict(temporal="follow", motionVectors="blender", stepsPerFrame=4, outputDataType="float")
    args = []
    for k, v in follow.items():
        args += ["--set", "%s=%s" % (k, v)]
    rc, _, err = run(shot / "shot.#.exr", "-o", tmp / "cli.#.exr", "-q", *args)
    assert rc == 0, err
    first, _ = read_image(str(shot / "shot.0001.exr"))
    sim = inkplay.Simulation(first.shape[1], first.shape[0], paper_dir=str(tmp), **follow)
    for n in range(1, 5):
        sim.deposit_file(str(shot / ("shot.%04d.exr" % n)))
        sim.step()
        sim.write(str(tmp / ("py.%04d.exr" % n)))
        cli, _ = read_image(str(tmp / ("cli.%04d.exr" % n)))
        py, _ = read_image(str(tmp / ("py.%04d.exr" % n)))
        assert np.array_equal(cli, py), n
    assert cli[..., 3].max() > 0.1  # there is ink to compare


def test_render_is_the_frame_before_colour_conversion(tmp):
    paths = shot(tmp, 1)
    sim = inkplay.Simulation(64, 48, **SETTINGS)
    sim.deposit(as_float(paths[0]))
    sim.step(5)
    rgba = sim.render()
    assert rgba.shape == (48, 64, 4) and rgba.dtype == np.float32
    assert rgba[24, 18, 3] > 0.5 and rgba[2, 60, 3] == 0  # ink on the stroke, none far from it
    assert np.all(rgba[2, 60, :3] == 1)  # bare white paper
    sim.write(str(tmp / "f.tif"))  # TIFF's file rule is the working space: the same numbers
    on_disk, _ = read_image(str(tmp / "f.tif"))
    assert np.array_equal(on_disk, rgba)


def test_single_plane_maps_of_fixed_planes_are_read_only_views_of_the_live_state(tmp):
    paths = shot(tmp, 1)
    sim = inkplay.Simulation(64, 48, **SETTINGS)
    sim.deposit(as_float(paths[0]))
    surface = sim.aov("surface")
    assert surface.shape == (48, 64) and not surface.flags.writeable
    before = surface.copy()
    sim.step(3)
    assert not np.array_equal(before, surface)  # the view follows the simulation
    assert np.array_equal(surface, sim.aov("surface"))
    water = sim.aov("water")  # its buffer is traded every step: a copy of now
    assert water.flags.writeable and np.array_equal(water, sim.aov("water"))
    flow = sim.aov("flow")  # several channels: a copy
    assert flow.shape == (48, 64, 3) and flow.flags.writeable
    assert sim.aov("velocity").shape == (48, 64, 2)
    assert set(inkplay.aov_names) >= {"water", "velocity", "fixture", "kappa"}
    del sim  # the view keeps the simulation alive
    assert np.isfinite(water).all()


def test_an_imagebuf_deposits_as_the_file_it_came_from(tmp):
    path = write_image(str(tmp / "a.exr"), stroke_rgba(w=40, h=32, cx=20, cy=16, r=8), dtype="float",
                       premultiply=True)
    one = inkplay.Simulation(40, 32, **SETTINGS)
    one.deposit(oiio.ImageBuf(path))  # ACEScg by the file rules, converted like the CLI's input
    two = inkplay.Simulation(40, 32, **SETTINGS)
    two.deposit_file(path)
    one.step()
    two.step()
    assert np.array_equal(one.render(), two.render())


def test_a_checkpoint_continues_exactly(tmp):
    paths = shot(tmp, 2)
    sim = inkplay.Simulation(64, 48, **SETTINGS)
    sim.deposit(as_float(paths[0]))
    sim.step()
    sim.save_checkpoint(str(tmp / "c.exr"))
    again = inkplay.Simulation.load_checkpoint(str(tmp / "c.exr"), **SETTINGS)
    assert again.step_count == sim.step_count == 3
    for s in (sim, again):
        s.deposit(as_float(paths[1]))
        s.step()
    assert np.array_equal(sim.render(), again.render())
    with pytest.raises(inkplay.Error, match="other parameters"):
        inkplay.Simulation.load_checkpoint(str(tmp / "c.exr"), omega=1.1, **SETTINGS)


def test_errors_are_exceptions_with_the_cli_messages_and_exit_codes(tmp):
    with pytest.raises(inkplay.Error) as e:
        inkplay.Simulation(8, 8, omega=2.5)
    assert "omega" in str(e.value) and e.value.exit_code == 78
    cli = run(tmp / "nothing.tif", "--set", "omega=2.5")[2]
    assert str(e.value) in cli  # the same message the CLI prints
    with pytest.raises(inkplay.Error, match="did you mean"):
        inkplay.Simulation(8, 8, omgea=1.2)
    bad = tmp / "bad.cfg"
    bad.write_text("omega, 1.2\nwaterAmont, 3\n")
    with pytest.raises(inkplay.Error, match=re.escape(str(bad)) + ":2"):
        inkplay.Simulation(8, 8, config=str(bad))
    sim = inkplay.Simulation(8, 8)
    with pytest.raises(inkplay.Error, match="16x8"):
        sim.deposit(np.zeros((8, 16, 4), np.float32))
    with pytest.raises(inkplay.Error, match="unknown AOV"):
        sim.aov("nope")
    with pytest.raises(inkplay.Error) as e:
        sim.deposit_file(str(tmp / "missing.tif"))
    assert "missing.tif" in str(e.value) and e.value.exit_code == 66


def test_the_readme_pipeline_script_runs(tmp):
    readme = open(os.path.join(SOURCE, "README.md")).read()
    script = re.search(r"```python\n(.*?)```", readme, re.S).group(1)
    assert len(script.strip().splitlines()) <= 12
    shot(tmp, 3)
    (tmp / "ink").mkdir()
    env = dict(os.environ, PYTHONPATH=os.path.dirname(inkplay.__file__))
    p = subprocess.run(["/usr/bin/python3", "-c", script], cwd=str(tmp), env=env, capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    for i in range(1, 4):
        assert read_image(str(tmp / "ink" / ("s.%04d.exr" % i)))[0][..., 3].max() > 0


def test_numbers_are_read_the_same_after_the_host_set_a_comma_decimal_locale(tmp):
    # A host (MLT, Kdenlive, a script that called setlocale) may set LC_NUMERIC: "1.3"
    # must still be 1.3, not 1 (strtod's reading in de_DE).
    script = (
        "import locale, sys, numpy as np\n"
        "sys.path.insert(0, %r)\n"
        "import inkplay\n"
        "if sys.argv[1] != 'C': locale.setlocale(locale.LC_NUMERIC, sys.argv[1])\n"
        "sim = inkplay.Simulation(48, 40, omega=1.3, waterAmount='2.5')\n"
        "img = np.zeros((40, 48, 4), np.float32); img[10:30, 10:30] = (0.3, 0.4, 0.5, 1)\n"
        "sim.deposit(img); sim.step(20)\n"
        "np.save(sys.argv[2], sim.render())\n" % os.environ.get("INKPLAY_PYTHON_DIR", os.path.join(SOURCE, "build", "python")))
    for loc, out in (("C", "c.npy"), ("de_DE.UTF-8", "de.npy")):
        p = subprocess.run(["/usr/bin/python3", "-c", script, loc, str(tmp / out)], capture_output=True, text=True,
                           timeout=120)
        assert p.returncode == 0, p.stderr  # (scripts/install-deps.sh --test makes the locale)
    assert np.array_equal(np.load(tmp / "c.npy"), np.load(tmp / "de.npy"))


def test_water_is_the_current_water_after_any_number_of_steps(tmp):
    sim = inkplay.Simulation(48, 40, stepsPerFrame=1, outputDataType="float")
    img = np.zeros((40, 48, 4), np.float32)
    img[10:30, 10:30] = (0.3, 0.4, 0.5, 1)
    sim.deposit(img)
    surface = sim.aov("surface")  # a live view: follows the state
    for steps in (1, 2):  # after an odd and an even number of steps
        sim.step(steps)
        sim.write(str(tmp / ("w%d.exr" % steps)), aovs=["water", "surface"])
        px, spec = read_image(str(tmp / ("w%d.exr" % steps)))
        names = list(spec.channelnames)
        assert np.array_equal(sim.aov("water"), px[..., names.index("water.Y")])
        assert np.array_equal(surface, px[..., names.index("surface.Y")])


def test_a_python_checkpoint_keeps_its_position_and_input(tmp):
    paths = shot(tmp, 3)
    sim = inkplay.Simulation(64, 48, input="shot s.####.tif", **SETTINGS)
    for path in paths[:2]:
        sim.deposit(as_float(path))
        sim.step()
    sim.step(1)
    assert sim.position == (2, 4)  # two frames deposited, four steps of the second run
    sim.save_checkpoint(str(tmp / "c.exr"))
    spec = oiio.ImageInput.open(str(tmp / "c.exr")).spec()
    assert spec.get_string_attribute("inkplay:next_frame") == "2"
    assert spec.get_string_attribute("inkplay:steps_done") == "4"
    assert spec.get_string_attribute("inkplay:input") == "shot s.####.tif"
    again = inkplay.Simulation.load_checkpoint(str(tmp / "c.exr"), input="shot s.####.tif", **SETTINGS)
    assert again.position == (2, 4)
    with pytest.raises(inkplay.Error, match="was made from another input"):
        inkplay.Simulation.load_checkpoint(str(tmp / "c.exr"), input="another shot", **SETTINGS)


def test_a_velocity_given_with_a_deposit_pushes_the_ink_and_a_wrong_shape_is_refused(tmp):
    frame = stroke_rgba(w=64, h=40, cx=32, cy=20, r=7)
    lean = {}
    for name, vx in (("still", 0.0), ("right", 0.5)):
        sim = inkplay.Simulation(64, 40, paper_dir=str(tmp), stepsPerFrame=4)
        velocity = np.zeros((40, 64, 2), np.float32)
        velocity[..., 0] = vx
        for _ in range(5):
            sim.deposit(frame, velocity=velocity)
            sim.step()
        alpha = sim.render()[..., 3]
        lean[name] = (alpha[:, 32:].sum() - alpha[:, :32].sum()) / alpha.sum()
    assert lean["right"] > lean["still"] + 0.02, lean
    with pytest.raises(inkplay.Error, match=r"shape \(40, 64, 2\)"):
        sim.deposit(frame, velocity=np.zeros((40, 64), np.float32))


def test_maps_given_with_a_deposit_direct_its_parameters_and_a_wrong_one_is_refused(tmp):
    frame = stroke_rgba(w=64, h=40, cx=32, cy=20, r=9)
    ramp = np.tile(np.linspace(0.0, 0.008, 64, dtype=np.float32), (40, 1))
    sim = inkplay.Simulation(64, 40, paper_dir=str(tmp), stepsPerFrame=4, epsilonS=0.001)
    sim.deposit(frame, maps={"epsilonS": ramp, "waterAmount": np.full((40, 64), 2.5, np.float32)})
    sim.step()
    direction = sim.aov("direction")
    assert np.array_equal(direction[..., 1], ramp)  # lambda, epsilonS, epsilonB
    assert np.all(direction[..., 0] == np.float32(0.5))
    # A constant map at the plain value: the plain parameter's bits.
    a = inkplay.Simulation(64, 40, paper_dir=str(tmp), stepsPerFrame=6)
    b = inkplay.Simulation(64, 40, paper_dir=str(tmp), stepsPerFrame=6)
    a.deposit(frame)
    b.deposit(frame, maps={"lambda": np.full((40, 64), 0.5, np.float32)})
    a.step(), b.step()
    assert np.array_equal(a.render(), b.render())
    with pytest.raises(inkplay.Error, match="'q2' takes no map; those that do: .*waterAmount"):
        sim.deposit(frame, maps={"q2": ramp})
    with pytest.raises(inkplay.Error, match=r"epsilonS must be an array of shape \(40, 64\)"):
        sim.deposit(frame, maps={"epsilonS": ramp[:, :10]})
    bad = ramp.copy()
    bad[3, 5] = 0.5
    with pytest.raises(inkplay.Error, match=r"epsilonS at \(5, 3\) is 0.5, outside \[0, 0.1\]"):
        sim.deposit(frame, maps={"epsilonS": bad})
    # A shot whose config directs by channels is never deposited from an array in silence.
    directed = inkplay.Simulation(64, 40, paper_dir=str(tmp), **{"object waterAmount": "hero*,3"})
    with pytest.raises(inkplay.Error, match=r"deposit_file\(path\) reads them"):
        directed.deposit(frame)


def test_a_palette_from_python_gives_the_clis_frames_and_its_pigments_as_arrays(tmp):
    paths = shot(tmp, 2)
    palette = "french-ultramarine, burnt-umber"
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "cli.#.exr", "--set", "stepsPerFrame=3", "--set",
                     "outputDataType=float", "--set", "pigments=" + palette, "-q")
    assert rc == 0, err
    sim = inkplay.Simulation(64, 48, paper_dir=str(tmp), pigments=palette, **SETTINGS)
    for i, path in enumerate(paths, start=1):
        sim.deposit(as_float(path))
        sim.step()
        sim.write(str(tmp / ("py.%04d.exr" % i)))
    for i in (1, 2):
        cli, _ = read_image(str(tmp / ("cli.%04d.exr" % i)))
        py, _ = read_image(str(tmp / ("py.%04d.exr" % i)))
        assert np.array_equal(cli, py), i
    pigments = sim.aov("pigments")  # per pigment: settled in this wash, flowing, dried under
    assert pigments.shape == (48, 64, 6)
    fixed_blue, flow_blue = pigments[..., 0], pigments[..., 1]
    assert np.array_equal(fixed_blue, sim.aov("fixture")[..., 0])
    assert (fixed_blue + flow_blue).max() > 0 and pigments[..., 3:5].max() > 0  # both pigments there
    with pytest.raises(Exception, match="no pigment 'mud'"):
        inkplay.Simulation(16, 16, pigments="mud")
