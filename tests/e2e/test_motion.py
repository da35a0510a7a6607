"""Moving shots (temporal follow, docs/model.md "Moving shots"): the paper and its ink
carried along motion vectors, on synthetic shots with exact vectors and on frames
Blender itself rendered (tests/blender/scene.py)."""
import os
import shutil
import sys

import numpy as np
import pytest

from conftest import SOURCE, render_blender, disc, read_image, run, write_image

sys.path.insert(0, os.path.join(SOURCE, "scripts"))
import look_stats  # noqa: E402

# Vectors in a layer "mv" as the synthetic shots write them: to the previous frame, y down.
CUSTOM = ["--set", "motionVectors=custom", "--set", "motionLayer=mv", "--set", "motionX=x", "--set", "motionY=y",
          "--set", "motionDirection=backward", "--set", "motionYAxis=down"]
FOLLOW = ["--set", "temporal=follow", *CUSTOM]
FLOAT = ["--set", "outputDataType=float", "-q"]


def channel(path, name):
    px, spec = read_image(str(path))
    return px[..., list(spec.channelnames).index(name)]


def write_frame(path, rgba, dx, dy):
    h, w = rgba.shape[:2]
    vectors = np.stack([np.broadcast_to(dx, (h, w)), np.broadcast_to(dy, (h, w))], -1)
    write_image(str(path), np.concatenate([rgba, vectors], -1), dtype="float",
                channels=["R", "G", "B", "A", "mv.x", "mv.y"], premultiply=True)


def blobs(w, h, offset_x):
    """A plate of ink blobs (alpha), shifted right by offset_x (sub-pixel, drawn analytically)."""
    a = np.zeros((h, w), np.float32)
    for cx, cy, r in ((14, 12, 5), (40, 30, 7), (70, 16, 6), (96, 34, 5), (58, 44, 4)):
        a = np.maximum(a, disc(w, h, cx + offset_x, cy, r))
    rgba = np.zeros((h, w, 4), np.float32)
    rgba[..., :3] = np.array([0.25, 0.3, 0.5], np.float32) * (a[..., None] > 0)
    rgba[..., 3] = a
    return rgba


def pan_shot(folder, frames=6, speed=3.5, w=120, h=56):
    """Everything moves right by `speed` px a frame (a camera pan): exact backward vectors."""
    for n in range(1, frames + 1):
        write_frame(folder / ("pan.%04d.exr" % n), blobs(w, h, speed * (n - 1)), -speed, 0.0)


def shift_of(a, b):
    """The horizontal shift of b against a, sub-pixel, from the peak of their circular
    cross-correlation (rows averaged) with a parabola through it."""
    a = a - a.mean()
    b = b - b.mean()
    spectrum = np.fft.fft(b, axis=1) * np.conj(np.fft.fft(a, axis=1))
    corr = np.real(np.fft.ifft(spectrum, axis=1)).sum(0)
    k = int(np.argmax(corr))
    l, c, r = corr[k - 1], corr[k], corr[(k + 1) % len(corr)]
    peak = k + 0.5 * (l - r) / (l - 2 * c + r)
    return peak if peak < len(corr) / 2 else peak - len(corr)


def test_in_follow_the_paper_and_the_dried_ink_move_with_a_pan_and_in_accumulate_they_stay(tmp):
    pan_shot(tmp)
    common = ["--set", "stepsPerFrame=30", "--aov", "grain,fixture", *FLOAT]
    rc, _, err = run(tmp / "pan.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, *common)
    assert rc == 0, err
    rc, _, err = run(tmp / "pan.#.exr", "-o", tmp / "a.#.exr", *CUSTOM, *common)
    assert rc == 0, err
    inner = np.s_[4:-4, 8:-8]  # (what came in at the left edge is fresh paper)
    for channel_name in ("grain.Y", "fixture.dye-cyan"):
        follow = shift_of(channel(tmp / "f.0004.exr", channel_name)[inner], channel(tmp / "f.0005.exr", channel_name)[inner])
        assert abs(follow - 3.5) < 0.25, (channel_name, follow)
    grain = shift_of(channel(tmp / "a.0004.exr", "grain.Y")[inner], channel(tmp / "a.0005.exr", "grain.Y")[inner])
    assert abs(grain) < 0.25, grain


def moving_disc(folder, frames=8, speed=4.0, w=112, h=48, r=8):
    for n in range(1, frames + 1):
        cx = 20 + speed * (n - 1)
        a = disc(w, h, cx, 24, r)
        rgba = np.zeros((h, w, 4), np.float32)
        rgba[..., :3] = np.array([0.2, 0.25, 0.45], np.float32) * (a[..., None] > 0)
        rgba[..., 3] = a
        dx = np.where(a > 0, -speed, 0).astype(np.float32)  # a renderer writes zero where nothing is
        write_frame(folder / ("disc.%04d.exr" % n), rgba, dx, np.zeros_like(dx))
    return 20 + speed * (frames - 1), r


def test_a_moving_disc_leaves_no_trail_in_follow_and_one_in_accumulate(tmp):
    cx, r = moving_disc(tmp)
    common = ["--set", "stepsPerFrame=40", *FLOAT]
    assert run(tmp / "disc.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, *common)[0] == 0
    assert run(tmp / "disc.#.exr", "-o", tmp / "a.#.exr", *CUSTOM, *common)[0] == 0
    # The spread margin: how far the same disc, still, bleeds in the same 8 x 40 steps.
    shutil.copy(tmp / "disc.0001.exr", tmp / "still.exr")
    assert run(tmp / "still.exr", "-o", tmp / "still_out.exr", "--set", "simStepExit=320", *FLOAT)[0] == 0
    still = read_image(str(tmp / "still_out.exr"))[0][..., 3]
    yy, xx = np.mgrid[0:48, 0:112]
    spread = np.hypot(xx - 20, yy - 24)[still > 0.01].max() - r
    assert 2 < spread < 20
    near = disc(112, 48, cx, 24, r + spread + 1) > 0
    outside = {}
    for mode in ("f", "a"):
        alpha = read_image(str(tmp / ("%s.0008.exr" % mode)))[0][..., 3]
        outside[mode] = alpha[~near].sum() / alpha[near].sum()
    assert outside["f"] < 0.05, outside
    assert outside["a"] > 0.3, outside  # the trail of every past position


def bilinear_shift_right(img, s):
    """img moved right by s px (s >= 0), bilinear; the columns that come in are NaN."""
    i, f = int(np.floor(s)), s - np.floor(s)
    out = np.full_like(img, np.nan)
    out[:, i + 1:] = (1 - f) * img[:, 1:img.shape[1] - i] + f * img[:, :img.shape[1] - i - 1]
    return out


def test_follow_flickers_a_third_as_much_as_the_shot_simulated_fresh_each_frame(tmp):
    # Frames 9 -> 10, once the ink has stopped spreading: before that, most of what
    # changes from one frame to the next is the stain's own growth (the same error,
    # frames 2 -> 3: 0.0088; 9 -> 10: 0.0034; fresh each frame: 0.017-0.019).
    pan_shot(tmp, frames=10)
    steps = 30
    assert run(tmp / "pan.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, "--set", "stepsPerFrame=%d" % steps, *FLOAT)[0] == 0
    fresh = []
    for n, name in ((9, "nine"), (10, "ten")):
        single = tmp / ("single_%s.exr" % name)  # (no frame number: a single image)
        shutil.copy(tmp / ("pan.%04d.exr" % n), single)
        out = tmp / ("fresh_%s.exr" % name)
        assert run(single, "-o", out, "--set", "simStepExit=%d" % (n * steps), *FLOAT)[0] == 0  # as old as the shot's
        fresh.append(read_image(str(out))[0])

    def warping_error(before, after):
        warped = bilinear_shift_right(before, 3.5)
        inner = np.isfinite(warped[..., 0])
        inner[:, -8:] = False
        return np.abs(after - warped)[inner].mean()

    follow = warping_error(read_image(str(tmp / "f.0009.exr"))[0], read_image(str(tmp / "f.0010.exr"))[0])
    per_frame = warping_error(*fresh)
    assert follow <= per_frame / 3, (follow, per_frame)


def test_zero_vectors_carry_nothing_so_follow_gives_the_bits_of_accumulate(tmp):
    # Dabs that do not overlap (a stroke being painted): each frame lands on paper no
    # frame before covered, where both modes deposit the same.
    w, h = 96, 40
    for n in range(1, 5):
        rgba = np.zeros((h, w, 4), np.float32)
        a = disc(w, h, 12 + 22 * (n - 1), 20, 6)
        rgba[..., :3] = 0.3 * (a[..., None] > 0)
        rgba[..., 3] = a
        write_frame(tmp / ("z.%04d.exr" % n), rgba, 0.0, 0.0)
    common = ["--set", "stepsPerFrame=25", "--set", "waterAmount=2.5", *FLOAT]  # (follow's own is 0.3)
    assert run(tmp / "z.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, *common)[0] == 0
    assert run(tmp / "z.#.exr", "-o", tmp / "a.#.exr", *CUSTOM, *common)[0] == 0
    for n in range(1, 5):
        f, a = read_image(str(tmp / ("f.%04d.exr" % n)))[0], read_image(str(tmp / ("a.%04d.exr" % n)))[0]
        assert np.array_equal(f, a), n
    assert a[..., 3].max() > 0.5


@pytest.mark.parametrize("shot", ["disc", "pan"])  # (a pan of 3.5 px moves the state by whole sites and a lag)
def test_follow_gives_the_same_bits_for_any_thread_count_and_in_resumed_chunks(tmp, shot):
    if shot == "disc":
        moving_disc(tmp, frames=6)
    else:
        pan_shot(tmp, frames=6)
    frames = tmp / (shot + ".#.exr")
    common = ["--set", "stepsPerFrame=12", *FOLLOW, *FLOAT]
    assert run(frames, "-o", tmp / "one.#.exr", "--threads", "1", *common)[0] == 0
    assert run(frames, "-o", tmp / "two.#.exr", "--threads", "2", *common)[0] == 0
    rc, _, err = run(frames, "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "5", *common)
    assert rc == 0, err
    for chunk in ("3-4", "5-6"):  # (each resumed mid-shot: the carry needs the frame before's vectors)
        rc, _, err = run(frames, "-o", tmp / "c.#.exr", "--frames", chunk, "--resume",
                         "--checkpoint-every", "5", *common)
        assert rc == 0, err
    for n in range(1, 7):
        one = read_image(str(tmp / ("one.%04d.exr" % n)))[0]
        assert np.array_equal(one, read_image(str(tmp / ("two.%04d.exr" % n)))[0]), n
        assert np.array_equal(one, read_image(str(tmp / ("c.%04d.exr" % n)))[0]), n


def test_a_frame_without_its_motion_layer_is_an_error_naming_it(tmp):
    moving_disc(tmp, frames=3)
    write_image(str(tmp / "disc.0002.exr"), np.zeros((48, 112, 4), np.float32), dtype="float")
    rc, _, err = run(tmp / "disc.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, "--set", "stepsPerFrame=2", "-q")
    assert rc != 0
    assert "disc.0002.exr" in err and "mv.x" in err, err
    assert not (tmp / "f.0002.exr").exists()


def test_a_vector_that_is_not_a_number_is_an_error_naming_the_frame_pixel_and_channel(tmp):
    moving_disc(tmp, frames=3)
    dx = np.zeros((48, 112), np.float32)
    dx[7, 30] = np.nan
    rgba = np.zeros((48, 112, 4), np.float32)
    write_frame(tmp / "disc.0003.exr", rgba, dx, np.zeros_like(dx))
    rc, _, err = run(tmp / "disc.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, "--set", "stepsPerFrame=2", "-q")
    assert rc == 65, err
    assert "disc.0003.exr: pixel (30, 7) channel mv.x is nan" in err, err


def test_follow_needs_consecutive_frames_and_a_named_convention(tmp):
    moving_disc(tmp, frames=4)
    rc, _, err = run(tmp / "disc.#.exr", "-o", tmp / "f.#.exr", *FOLLOW, "--frames", "1,3")
    assert rc != 0 and "from frame 1 to 3" in err and "without gaps" in err, err
    rc, _, err = run(tmp / "disc.#.exr", "-o", tmp / "f.#.exr", "--set", "temporal=follow", "--set",
                     "motionVectors=custom")
    assert rc != 0 and "motionX" in err, err


def test_a_velocity_layer_pushes_the_ink_the_way_it_points(tmp):
    # A still disc, five frames, its velocity layer pointing right, or left: each frame's
    # deposit starts the flow that way (as initialVelocity does, per site).
    w, h = 80, 40
    rgba = np.zeros((h, w, 4), np.float32)
    a = disc(w, h, 40, 20, 7)
    rgba[..., :3] = 0.3 * (a[..., None] > 0)
    rgba[..., 3] = a
    for n in range(1, 6):
        write_frame(tmp / ("r.%04d.exr" % n), rgba, np.where(a > 0, 4.0, 0.0), 0.0)
        write_frame(tmp / ("l.%04d.exr" % n), rgba, np.where(a > 0, -4.0, 0.0), 0.0)
    push = ["--set", "velocityVectors=custom", "--set", "velocityLayer=mv", "--set", "velocityX=x", "--set",
            "velocityY=y", "--set", "velocityDirection=forward", "--set", "velocityYAxis=down"]
    common = ["--set", "stepsPerFrame=4", *FLOAT]

    def lean(path):  # the ink that spread out of the disc: right less left, of all of it
        alpha = read_image(str(path))[0][..., 3] * (disc(w, h, 40, 20, 8) == 0)
        return (alpha[:, 40:].sum() - alpha[:, :40].sum()) / alpha.sum()

    assert run(tmp / "r.#.exr", "-o", tmp / "plain.#.exr", *common)[0] == 0
    for side in "rl":
        rc, _, err = run(tmp / ("%s.#.exr" % side), "-o", tmp / ("%s_out.#.exr" % side), *push, *common)
        assert rc == 0, err
    plain = lean(tmp / "plain.0005.exr")
    assert lean(tmp / "r_out.0005.exr") > plain + 0.04  # (measured: 0.079 against 0.018)
    assert lean(tmp / "l_out.0005.exr") < plain - 0.04


@pytest.fixture(scope="module")
def blender_pan(tmp_path_factory):
    """Six frames: the sphere crosses right 20 px a frame and rises 1.5, the camera pans
    right 2 px a frame; the cylinder stands."""
    return render_blender(tmp_path_factory.mktemp("blender_pan"), 6, "--pan", "2", "--rise", "1.5")


def test_the_blender_preset_reads_cycles_vectors_as_they_move(blender_pan, tmp):
    rc, _, err = run(blender_pan / "shot.#.exr", "-o", tmp / "f.#.exr", "--set", "temporal=follow",
                     "--set", "motionVectors=blender", "--set", "stepsPerFrame=3", "--aov", "motion", "--frames", "1-4",
                     "--set", "outputDataType=float")
    assert rc == 0, err
    assert "motion: ViewLayer.Vector.X, ViewLayer.Vector.Y" in err and "motionVectors blender" in err, err
    px, spec = read_image(str(blender_pan / "shot.0004.exr"))
    names = list(spec.channelnames)
    index = px[..., names.index("ViewLayer.IndexOB.X")]
    solid = px[..., names.index("ViewLayer.Combined.A")] > 0.99
    mx, my = channel(tmp / "f.0004.exr", "motion.x"), channel(tmp / "f.0004.exr", "motion.y")
    sphere, cylinder = (index == 1) & solid, (index == 2) & solid
    assert sphere.sum() > 100 and cylinder.sum() > 100
    # backward, in sites, y down: the sphere was 18 px left and 1.5 px lower on screen,
    # the cylinder 2 px right (the camera went right)
    assert np.median(mx[sphere]) == pytest.approx(-18, abs=0.05)
    assert np.median(my[sphere]) == pytest.approx(1.5, abs=0.05)
    assert np.median(mx[cylinder]) == pytest.approx(2, abs=0.05)
    assert np.median(my[cylinder]) == pytest.approx(0, abs=0.05)


def dilated(mask, r):
    out = mask.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx * dx + dy * dy <= r * r:
                out |= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


def test_a_blender_shot_in_follow_leaves_no_trail_of_the_sphere(blender_pan, tmp):
    common = ["--set", "motionVectors=blender", "--set", "stepsPerFrame=20", *FLOAT]
    assert run(blender_pan / "shot.#.exr", "-o", tmp / "f.#.exr", "--set", "temporal=follow", *common)[0] == 0
    assert run(blender_pan / "shot.#.exr", "-o", tmp / "a.#.exr", *common)[0] == 0

    def layer(n, name):
        px, spec = read_image(str(blender_pan / ("shot.%04d.exr" % n)))
        return px[..., list(spec.channelnames).index(name)]

    # where the sphere was in frames 1-4 and, well away, nothing is in frame 6
    was = np.zeros(layer(1, "ViewLayer.IndexOB.X").shape, bool)
    for n in range(1, 5):
        was |= layer(n, "ViewLayer.IndexOB.X") == 1
    trail = was & ~dilated(layer(6, "ViewLayer.Combined.A") > 0.01, 8)
    assert trail.sum() > 300
    ink = {mode: read_image(str(tmp / ("%s.0006.exr" % mode)))[0][..., 3][trail].mean() for mode in "fa"}
    assert ink["a"] > 0.3 and ink["f"] < 0.05, ink


def test_follow_without_motion_vectors_is_a_write_on_that_dries_in_the_renders_colour_and_width(tmp):
    """A stroke being drawn (each frame the whole stroke so far, 8 frames, then frames
    without input, 10 steps a frame): in follow with motionVectors none, nothing moves and
    each site takes ink once, as a pen's line (follow's waterAmount 0.3), so the stroke
    dries in the render's colour and width, its oldest quarter like its newest; in
    accumulate every frame deposits again where it covers, and the oldest darkens."""
    w, h = 160, 48
    colour = (0.30, 0.40, 0.70)  # the render's, in the TIFF's sRGB
    yy, xx = np.mgrid[0:h, 0:w]
    for n in range(1, 9):
        a = np.clip(6.5 - np.abs(yy - 24), 0, 1) * ((xx >= 20) & (xx < 20 + 15 * n))
        img = np.zeros((h, w, 4), np.float32)
        img[..., :3] = np.array(colour, np.float32) * (a[..., None] > 0)
        img[..., 3] = a
        write_image(str(tmp / ("w.%04d.tif" % n)), img)
    rendered = (np.clip(6.5 - np.abs(yy - 24), 0, 1)[:, 0] >= 0.5).sum()  # 13 rows
    quarters, colour_error, width = {}, {}, {}
    for mode in ("accumulate", "follow"):
        rc, _, err = run(tmp / "w.#.tif", "-o", tmp / (mode + ".#.exr"), "--set", "temporal=" + mode, "--set",
                         "stepsPerFrame=10", "--set", "simStepExit=60")
        assert rc == 0, err
        if mode == "follow":
            assert "a write-on" in err  # the start-up report says what the mode does
        over, _ = look_stats.read_over_white(str(tmp / (mode + ".0060.exr")))
        core = look_stats.delta_e(over[21:28, 20:140], colour)  # the stroke's middle rows, in CIE76
        quarters[mode] = [float(np.median(core[:, 30 * i:30 * i + 30])) for i in range(4)]
        colour_error[mode] = float(np.median(core))
        density = 1 - over[..., 1]  # across the stroke, averaged along it: the width at half the middle's
        across = density[:, 30:130].mean(1)
        width[mode] = (across >= 0.5 * np.median(density[21:28, 20:140])).sum() / rendered
    print(quarters, colour_error, width)
    follow, accumulate = quarters["follow"], quarters["accumulate"]
    assert colour_error["follow"] <= 15  # (measured: 12.6; 48 at accumulate's waterAmount 2.5)
    assert max(follow) - min(follow) <= 6  # (3.4)
    assert width["follow"] <= 1.4  # (1.0; more than 3 at 2.5)
    assert colour_error["accumulate"] > 30 and accumulate[0] > accumulate[3] + 10  # (41; 56 against 38)


def test_a_shadow_that_moves_off_a_surface_leaves_it_within_four_frames(tmp):
    """A still plate (motionVectors none: nothing moves), its left half in shadow (the
    render's colour x 0.45) for 8 frames, then lit: follow relaxes the ink's colour
    toward the frame's by refreshRate, so 4 frames after the shadow left, the half it
    covered reads within 10 % of the lit half's density."""
    w, h = 96, 64
    for n in range(1, 13):
        img = np.zeros((h, w, 4), np.float32)
        img[12:52, 16:80, :3] = (0.5, 0.55, 0.7)
        img[12:52, 16:80, 3] = 1
        if n <= 8:
            img[12:52, 16:48, :3] *= 0.45
        write_image(str(tmp / ("s.%04d.tif" % n)), img)
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "o.#.exr", "--set", "temporal=follow")
    assert rc == 0, err

    def shadowed_over_lit(n):
        density = look_stats.read_density(str(tmp / ("o.%04d.exr" % n)))
        return density[20:44, 22:42].mean() / density[20:44, 54:74].mean()

    print([round(shadowed_over_lit(n), 3) for n in range(8, 13)])
    assert shadowed_over_lit(8) > 1.2  # (measured: 1.29, the shadow in the ink)
    assert shadowed_over_lit(12) < 1.1  # (1.05; 1.19 at refreshRate 0.15)


def high_frequency_energy(density, inside):
    """The energy of the density's detail finer than 7 sites (it less its 7 x 7 mean)."""
    return float(((density - look_stats.box_mean(density))[inside] ** 2).sum())


@pytest.mark.parametrize("speed", [
    1.0,
    0.37,  # (measured: 0.91; 0.79 with a bilinear sampling by the lag, 0.72 with the bilinear carry)
    pytest.param(0.5, marks=pytest.mark.xfail(strict=True, reason=(
        "a lag of half a site, the worst case: the frame written is sampled halfway between the sites, where "
        "every interpolating kernel takes the Nyquist frequency (0.82)"))),
])
def test_a_pan_keeps_the_fine_structure_of_the_ink(tmp, speed):
    """A disc of ink on a pan of `speed` px a frame for 48 frames, against the same disc
    standing still: the ink's detail (its density's energy finer than 7 sites, inside the
    disc) at frame 48 is at least 90 % of the still shot's (issue 36)."""
    w, h, r = 192, 96, 30
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    for name, s in (("pan", speed), ("still", 0.0)):
        for n in range(1, 49):
            a = np.clip(r - np.hypot(xx - 80 - s * (n - 1), yy - 48) + 0.5, 0, 1)
            rgba = np.zeros((h, w, 4), np.float32)
            rgba[..., :3] = np.array([0.25, 0.3, 0.5], np.float32) * a[..., None]
            rgba[..., 3] = a
            write_frame(tmp / ("%s.%04d.exr" % (name, n)), rgba, -s, 0.0)
        rc, _, err = run(tmp / ("%s.#.exr" % name), "-o", tmp / ("o%s.#.exr" % name), *FOLLOW, "-q")
        assert rc == 0, err
    energy = {}
    for name, s in (("pan", speed), ("still", 0.0)):
        inside = np.hypot(xx - 80 - s * 47, yy - 48) < r - 4
        energy[name] = high_frequency_energy(look_stats.read_density(str(tmp / ("o%s.0048.exr" % name))), inside)
    print(speed, energy["pan"] / energy["still"])
    assert energy["pan"] >= 0.9 * energy["still"]
