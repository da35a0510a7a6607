"""Papers per object (docs/art-direction.md "Papers per object"): another paper preset
inside Cryptomatte objects and mattes, blended by coverage, in config blocks; checked
on frames Blender itself rendered (tests/blender/scene.py)."""
import numpy as np
import pytest

from conftest import render_blender, read_image, run

FLOAT = ["--set", "outputDataType=float"]


def channel(path, name):
    px, spec = read_image(str(path))
    return px[..., list(spec.channelnames).index(name)]


def shrink(mask, n=2):
    for _ in range(n):
        mask = mask & np.roll(mask, 1, 0) & np.roll(mask, -1, 0) & np.roll(mask, 1, 1) & np.roll(mask, -1, 1)
    return mask


@pytest.fixture(scope="module")
def panning_shot(tmp_path_factory):
    """Three frames, the camera panning 6 px a frame: the sphere and cylinder move."""
    return render_blender(tmp_path_factory.mktemp("blender_papers"), 3, "--pan", "6")


def render(tmp, shot, name, config, *extra):
    (tmp / (name + ".txt")).write_text(config)
    rc, _, err = run(tmp / (name + ".txt"), shot / "shot.#.exr", "-o", tmp / name / "o.#.exr",
                     "--set", "stepsPerFrame=40", "--aov", "height,grain,direction", *extra, *FLOAT)
    assert rc == 0, err
    return err


@pytest.mark.parametrize("temporal", ["accumulate", "follow"])
def test_the_sphere_stands_on_its_own_paper_and_the_rest_on_the_shots(panning_shot, tmp, temporal):
    mode = ["--set", "temporal=follow", "--set", "motionVectors=blender"] if temporal == "follow" else []
    err = render(tmp, panning_shot, "mixed", "paper, hot-press\n[object hero_sphere]\npaper, xuan\n", *mode)
    assert "paper = xuan inside the objects 'hero_sphere'" in err, err
    assert "k2 = 0.1 inside the objects 'hero_sphere' of the Cryptomatte CryptoObject (paper xuan's)" in err, err
    render(tmp, panning_shot, "xuan", "paper, xuan\n", *mode)
    render(tmp, panning_shot, "hot", "paper, hot-press\n", *mode)
    for n in (1, 2, 3):
        frame = "o.%04d.exr" % n
        height = {k: channel(tmp / k / frame, "height.Y") for k in ("mixed", "xuan", "hot")}
        index = channel(panning_shot / ("shot.%04d.exr" % n), "ViewLayer.IndexOB.X")  # Blender's: 1 the sphere
        inside, outside = shrink(index == 1), shrink(index != 1)  # (Cycles filters the matte over ~1.5 px)
        assert inside.sum() > 100
        # The paper's relief, bit for bit: the rice paper's inside the sphere (carried
        # with it in follow), the hot-press' around it.
        assert np.array_equal(height["mixed"][inside], height["xuan"][inside]), n
        assert np.array_equal(height["mixed"][outside], height["hot"][outside]), n
        grain = {k: channel(tmp / k / frame, "grain.Y") for k in ("mixed", "xuan")}
        assert np.array_equal(grain["mixed"][inside], grain["xuan"][inside]), n
        # The rice paper's blocking and pinning inside, the shot's outside.
        k2 = channel(tmp / "mixed" / frame, "direction.k2")
        assert np.all(k2[inside] == np.float32(0.1)) and np.all(k2[outside] == np.float32(0.2)), n
        edge = ~inside & ~outside
        between = (height["mixed"][edge] != height["xuan"][edge]) & (height["mixed"][edge] != height["hot"][edge])
        assert between.sum() > 10  # blended by the antialiased coverage


def test_blocks_of_settings_per_object_and_per_matte_and_their_errors(panning_shot, tmp):
    blocks = ("paper, hot-press\n"
              "[object hero*]\nwaterAmount, 3\npaper, xuan\nk2, 0.3\n"
              "[matte ViewLayer.Depth.Z]\nepsilonS, 0.004\n"
              "[shot]\nobject waterAmount, prop*, 0.5\n")
    (tmp / "blocks.txt").write_text(blocks)
    rc, out, err = run("--check", tmp / "blocks.txt")
    assert rc == 0, err
    text = out + err
    assert "object waterAmount   = hero*, 3, prop*, 0.5" in text, text
    assert "object k2            = hero*, 0.3" in text, text
    # The paper's own k2 first, the block's after it: the block wins.
    lines = [l for l in text.splitlines() if l.startswith("art direction: k2")]
    assert lines == ["art direction: k2 = 0.1 inside the objects 'hero*' of the Cryptomatte CryptoObject "
                     "(paper xuan's)",
                     "art direction: k2 = 0.3 inside the objects 'hero*' of the Cryptomatte CryptoObject"], lines
    assert "(not per site: its q3 0.5; the shot's value holds)" in text, text
    bad = ("[object hero*]\nwaterAmount, 3\nwaterAmount, 4\nq2, 0.5\nfrobnicate, 1\n"
           "[thing hero*]\n[object hero*\nmap paper, ctrl.R, 0, 1\n")
    (tmp / "bad.txt").write_text(bad)
    rc, _, err = run("--check", tmp / "bad.txt")
    assert rc == 78, err
    for expected in ("bad.txt:3: waterAmount: set twice in [object hero*]: lines 2 and 3",
                     "bad.txt:4: q2: 'q2' is not set inside [object hero*]: only these take a value per object:",
                     "bad.txt:5: frobnicate: unknown parameter inside [object hero*]",
                     "bad.txt:6: '[thing hero*]': a block is [object NAME]",
                     "bad.txt:7: [object hero*: a block's line is [object NAME], [matte CHANNEL] or [shot]"):
        assert expected in err, err
    (tmp / "map.txt").write_text("map paper, ctrl.R, 0, 1\n")
    rc, _, err = run("--check", tmp / "map.txt")
    assert rc == 78 and "a paper is a preset, not a number: it takes no map" in err, err
    rc, _, err = run("--check", tmp / "blocks.txt", "--set", "object paper=hero*,vellum")
    assert rc == 78 and "'vellum' is not one of" in err, err


def test_papers_per_object_give_the_same_bits_in_resumed_chunks_and_for_any_thread_count(panning_shot, tmp):
    config = "paper, cold-press\n[object hero_sphere]\npaper, xuan\n[object prop_cylinder]\npaper, blank\n"
    (tmp / "c.txt").write_text(config)
    common = [tmp / "c.txt", panning_shot / "shot.#.exr", "--set", "stepsPerFrame=12", *FLOAT]
    assert run(*common, "-o", tmp / "one.#.exr", "--threads", "1")[0] == 0
    assert run(*common, "-o", tmp / "two.#.exr", "--threads", "2")[0] == 0
    rc, _, err = run(*common, "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "5")
    assert rc == 0, err
    rc, _, err = run(*common, "-o", tmp / "c.#.exr", "--frames", "3", "--resume", "--checkpoint-every", "5")
    assert rc == 0, err
    for n in (1, 2, 3):
        one = read_image(str(tmp / ("one.%04d.exr" % n)))[0]
        assert np.array_equal(one, read_image(str(tmp / ("two.%04d.exr" % n)))[0]), n
        assert np.array_equal(one, read_image(str(tmp / ("c.%04d.exr" % n)))[0]), n
