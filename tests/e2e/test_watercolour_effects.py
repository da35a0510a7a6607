"""Dry-brush and backruns (docs/pigments.md "Effects"), on the real binary: what a
watercolourist names, and the parameters that make it."""
import glob

import numpy as np
import pytest

from conftest import disc, read_image, run, write_image


def layer(px, spec, name):
    return px[..., list(spec.channelnames).index(name)]


def density(px):
    """Optical density over white of the premultiplied output."""
    a = px[..., 3:4]
    return -np.log10(np.clip((px[..., :3] + (1 - a)).mean(axis=2), 1e-4, 1))


def blue_square(size, lo, hi):
    """An opaque square of a blue wash, [lo, hi) on both axes."""
    img = np.zeros((size, size, 4), np.float32)
    img[lo:hi, lo:hi] = (0.3, 0.35, 0.75, 1)
    return img


@pytest.mark.parametrize("paper", ["cold-press", "sized-xuan"])
def test_dry_brush_touches_only_the_papers_peaks_when_the_brush_is_dry(tmp, paper):
    write_image(str(tmp / "square.tif"), blue_square(128, 24, 104))
    square = (slice(28, 100), slice(28, 100))
    coverage = []
    for water in ("0.3", "0.5", "1.2"):
        rc, _, err = run(tmp / "square.tif", "-o", tmp / "dry.#.exr", "-q", "--set", "simStepExit=1", "--set",
                         "stepsPerFrame=1500", "--set", "dryBrushWater=1", "--set", "waterAmount=" + water, "--set",
                         "paper=" + paper, "--aov", "height,fixture,water")
        assert rc == 0, err
        px, spec = read_image(str(tmp / "dry.0001.exr"))
        assert layer(px, spec, "water.Y").max() == 0
        height = layer(px, spec, "height.Y")[square]
        covered = layer(px, spec, "fixture.dye-cyan")[square] > 1e-3
        coverage.append(covered.mean())
        if water == "0.3":  # a dry brush: only the peaks
            assert np.median(height[covered]) > np.median(height) + 0.15, (np.median(height[covered]), np.median(height))
    print(paper, "coverage at water 0.3, 0.5, 1.2:", coverage)
    assert coverage[0] < coverage[1] < coverage[2]
    assert coverage[0] < 0.5 and coverage[2] > 0.99
    # Off (the default): a brush of any water covers its whole stamp.
    rc, _, err = run(tmp / "square.tif", "-o", tmp / "off.#.exr", "-q", "--set", "simStepExit=1", "--set",
                     "stepsPerFrame=1500", "--set", "waterAmount=0.3", "--set", "paper=" + paper, "--aov", "fixture")
    assert rc == 0, err
    px, spec = read_image(str(tmp / "off.0001.exr"))
    assert (layer(px, spec, "fixture.dye-cyan")[square] > 1e-3).mean() > 0.99


@pytest.mark.xfail(strict=True, reason="with conserved pigment (docs/model.md 'Conservative transport') the clear "
                   "drop's pigment-free water no longer leaves a pale middle: the transport's diffusion evens it "
                   "out; the bloom needs its own mechanism")
@pytest.mark.parametrize("palette", ["", "french-ultramarine"])
def test_water_dropped_into_a_drying_wash_makes_a_backrun(tmp, palette):
    # A wash, then 500 steps later (damp, not dry) a drop of clear water with much water
    # (an EXR water layer): it pushes the wash's pigment out into a darker ragged ring
    # and leaves its middle pale (a bloom).
    size = 160
    wash = blue_square(size, 20, 140)
    drop = np.zeros((size, size, 5), np.float32)
    drop[..., :3] = 1  # white: no pigment
    drop[..., 3] = disc(size, size, 80, 80, 12)
    drop[..., 4] = drop[..., 3] * 10
    write_image(str(tmp / "b.0001.exr"), wash, dtype="float")
    write_image(str(tmp / "b.0002.exr"), drop, dtype="float", channels=["R", "G", "B", "A", "water.Y"])
    rc, _, err = run(tmp / "b.#.exr", "-o", tmp / "o.#.exr", "-q", "--set", "stepsPerFrame=500", "--set",
                     "simStepExit=10", "--set", "pigments=" + palette, "--aov", "water")
    assert rc == 0, err
    px, spec = read_image(sorted(glob.glob(str(tmp / "o.*.exr")))[-1])
    assert layer(px, spec, "water.Y").max() == 0  # dried
    d = density(px)
    yy, xx = np.mgrid[0:size, 0:size]
    r = np.hypot(xx - 80, yy - 80)
    far = d[(r > 52) & (r < 58)].mean()
    profile = [d[(r >= k) & (r < k + 3)].mean() / far for k in range(0, 51, 3)]
    print(palette or "thesis ink", " ".join("%.2f" % p for p in profile))
    assert d[r < 9].mean() < 0.97 * far  # the pale middle
    assert max(profile) > 1.3  # the darker rim the water pushed the pigment into
    ring = int(np.argmax(profile)) * 3
    assert 15 <= ring <= 40  # outside the drop, inside the wash
