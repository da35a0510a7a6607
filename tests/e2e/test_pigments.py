"""Pigments (docs/pigments.md): a palette's colours rendered by Kubelka-Munk,
and the effects of each pigment's granularity and staining, on the real binary."""
import numpy as np
import pytest

from conftest import disc, read_image, run, write_image

# Two pigments alike but for one property (K and S of Curtis' French Ultramarine).
BLUE = "0.86, 0.86, 0.06, 0.005, 0.005, 0.09"
OWN = {
    "flat-blue": BLUE + ", 0.01, 3.1, 0",
    "granular-blue": BLUE + ", 0.01, 3.1, 0.9",
    "staining-blue": BLUE + ", 0.01, 9, 0",
    "lifting-blue": BLUE + ", 0.01, 1, 0",
}


def config(folder, *lines):
    path = folder / "pigments.txt"
    path.write_text("".join("pigment, %s, %s\n" % kv for kv in OWN.items()) + "".join(l + "\n" for l in lines))
    return path


def square(size, side, rgb, alpha=1.0):
    img = np.zeros((size, size, 4), np.float32)
    lo, hi = (size - side) // 2, (size + side) // 2
    img[lo:hi, lo:hi, :3] = rgb
    img[lo:hi, lo:hi, 3] = alpha
    return img


def layer(px, spec, name):
    return px[..., list(spec.channelnames).index(name)]


def density(px):
    """Optical density over white of the premultiplied output (-log10 of the mean
    reflectance of the three channels)."""
    a = px[..., 3:4]
    over_white = px[..., :3] + (1 - a)
    return -np.log10(np.clip(over_white.mean(axis=2), 1e-4, 1))


def test_a_palette_renders_the_input_colour_by_kubelka_munk(tmp):
    # A flat patch of a colour the dyes can show, while still wet (no flow yet to
    # move it): the output over white is the input colour.
    write_image(str(tmp / "patch.exr"), square(64, 40, (0.6, 0.35, 0.2)), dtype="float")
    rc, _, err = run(tmp / "patch.exr", "-o", tmp / "dye.#.exr", "--set", "simStepExit=1", "--set",
                     "pigments=dye-cyan, dye-magenta, dye-yellow", "--set", "outputColorSpace=ACEScg",
                     "--set", "inputColorSpace=ACEScg")
    assert rc == 0, err
    px, _ = read_image(str(tmp / "dye.0001.exr"))
    over_white = px[32, 32, :3] + (1 - px[32, 32, 3])  # (premultiplied: alpha is the ink's coverage)
    assert np.allclose(over_white, (0.6, 0.35, 0.2), atol=0.01), over_white


def test_unknown_and_bad_pigments_are_named(tmp):
    write_image(str(tmp / "in.tif"), square(32, 16, (0.3, 0.3, 0.8)))
    rc, _, err = run(tmp / "in.tif", "-o", tmp / "o.#.exr", "--set", "pigments=french-ultramarine, unobtainium")
    assert rc == 78 and "no pigment 'unobtainium'" in err and "french-ultramarine" in err, err
    bad = tmp / "bad.txt"
    bad.write_text("pigment, mud, 0, 0, 0, 0, 0, 0, 0.01, 1, 0\npigment, grit, 1, 1, 1, 0, 0, 0, 0.01, 1, 1.5\n")
    rc, _, err = run(bad, tmp / "in.tif", "-o", tmp / "o.#.exr", "--set", "pigments=mud")
    assert rc == 78 and "bad.txt:2" in err and "granularity 1.5" in err, err
    bad.write_text("pigment, mud, 0, 0, 0, 0, 0, 0, 0.01, 1, 0\n")
    rc, _, err = run(bad, tmp / "in.tif", "-o", tmp / "o.#.exr", "--set", "pigments=mud")
    assert rc == 78 and "bad.txt:1: pigment mud" in err and "neither absorbs nor scatters" in err, err


def test_the_default_palette_is_three_dyes_close_to_the_thesis_ink_which_none_or_empty_still_gives(tmp):
    write_image(str(tmp / "wash.tif"), square(96, 40, (0.45, 0.5, 0.62)))
    out = {}
    for name, sets in (("default", []), ("none", ["--set", "pigments=none"]), ("empty", ["--set", "pigments="])):
        rc, _, err = run(tmp / "wash.tif", "-o", tmp / (name + ".#.exr"), "-q", "--set", "simStepExit=1", "--set",
                         "stepsPerFrame=1200", "--aov", "fixture", *sets)
        assert rc == 0, err
        out[name] = read_image(str(tmp / (name + ".0001.exr")))
    (dyes, dyes_spec), (none, _), (empty, _) = out["default"], out["none"], out["empty"]
    assert np.array_equal(none, empty)  # none and the empty value: the thesis ink, bit for bit
    assert "fixture.dye-cyan" in dyes_spec.channelnames  # the default carries the dyes
    over = lambda px: px[..., :3] + (1 - px[..., 3:4])
    inked = (dyes[..., 3] > 0.01) | (none[..., 3] > 0.01)
    diff = np.abs(over(dyes) - over(none)).max(-1)[inked]
    print("default vs thesis ink: median %.4f, p90 %.4f" % (np.median(diff), np.percentile(diff, 90)))
    assert 0 < np.median(diff) < 0.03 and np.percentile(diff, 90) < 0.1  # close (docs/pigments.md), not the same


def dried_wash(tmp, pigment, *sets, steps=4000, name=None):
    name = name or pigment
    write_image(str(tmp / "wash.tif"), square(160, 120, (0.3, 0.35, 0.75)))
    args = [config(tmp), tmp / "wash.tif", "-o", tmp / (name + ".#.exr"), "-q", "--set", "simStepExit=1", "--set",
            "stepsPerFrame=%d" % steps, "--set", "pigments=" + pigment, "--aov", "height,water,fixture,flow,pigments"]
    for s in sets:
        args += ["--set", s]
    rc, _, err = run(*args)
    assert rc == 0, err
    return read_image(str(tmp / (name + ".0001.exr")))


@pytest.mark.parametrize("paper", ["sized-xuan", "cold-press"])
def test_granulating_pigment_settles_in_the_papers_valleys(tmp, paper):
    # (On xuan papers the height is the fibres' density, on cold-press a felt.)
    # Granulation alone: the relief's uneven drying (on, unless set, for a palette whose
    # pigments do not granulate: it draws ink to the peaks, r ~ +0.9) and the faster
    # settling on fibres (fibreFixture: every pigment on the fibres, r 0.71 on
    # sized-xuan, where the height is the fibres') off for both.
    r = {}
    for pigment in ("flat-blue", "granular-blue"):
        px, spec = dried_wash(tmp, pigment, "paper=" + paper, "epsilonRelief=0", "fibreFixture=0")
        assert layer(px, spec, "water.Y").max() == 0  # dried
        core = (slice(40, 120), slice(40, 120))
        d, height = density(px)[core].ravel(), layer(px, spec, "height.Y")[core].ravel()
        r[pigment] = np.corrcoef(d, height)[0, 1]
    print(paper, r)
    # granularity 0: the paper's height does not show beyond what the fibres' own blocking
    # gives the flow (r 0.13 on sized-xuan, -0.06 on cold-press)
    assert abs(r["flat-blue"]) < 0.2
    assert r["granular-blue"] < -0.4  # 0.9: the pigment lies in the valleys


def test_staining_pigment_stays_and_the_rest_lifts_when_rewetted(tmp):
    # The fixed share while the wash is wet: larger for the staining pigment.
    share = {}
    for pigment in ("staining-blue", "lifting-blue"):
        px, spec = dried_wash(tmp, pigment, steps=300, name=pigment + "-wet")
        fixed = (layer(px, spec, "fixture.%s" % pigment) + layer(px, spec, "pigments.%s.under" % pigment)).sum()
        flowing = (layer(px, spec, "flow.%s" % pigment) * layer(px, spec, "water.Y")).sum()
        share[pigment] = fixed / (fixed + flowing)
    print("fixed share while wet", share)
    assert share["staining-blue"] > share["lifting-blue"] + 0.03
    # A dried wash, then a stamp of clear water over its middle: the non-staining
    # pigment is lifted and carried out toward the water's rim; without lifting
    # (pigmentRate and liftShare 0: MoXi's fixture alone) nothing leaves. Measured: the share of the dried pigment
    # inside the water's stamp (4 px in from its edge) that left it.
    size = 160
    wash = square(size, 120, (0.3, 0.35, 0.75))
    water = np.zeros((size, size, 4), np.float32)
    water[..., :3] = 1.0  # white: no pigment
    water[..., 3] = disc(size, size, size / 2, size / 2, 30)
    write_image(str(tmp / "rewet.0001.tif"), wash)
    write_image(str(tmp / "rewet.0002.tif"), water)
    moved = {}
    for pigment, rate in (("staining-blue", "0.5"), ("lifting-blue", "0.5"), ("lifting-blue", "0")):
        out = tmp / ("%s-%s.#.exr" % (pigment, rate))
        rc, _, err = run(config(tmp), tmp / "rewet.#.tif", "-o", out, "-q", "--set", "stepsPerFrame=4000", "--set",
                         "pigments=" + pigment, "--set", "pigmentRate=" + rate, "--set", "liftShare=" + rate,
                         "--aov", "pigments,water")
        assert rc == 0, err
        first, spec = read_image(str(out).replace("#", "0001"))
        second, _ = read_image(str(out).replace("#", "0002"))
        assert layer(second, spec, "water.Y").max() == 0
        on_paper = lambda px: sum(layer(px, spec, "pigments.%s.%s" % (pigment, k)) for k in ("fixed", "under"))
        a, b = on_paper(first), on_paper(second)
        inside = disc(size, size, size / 2, size / 2, 26) > 0.5
        moved[(pigment, rate)] = 1 - b[inside].sum() / a[inside].sum()
    print("share of the dried pigment the clear water carried away", moved)
    assert abs(moved[("lifting-blue", "0")]) < 1e-3  # MoXi's fixture alone never lifts
    assert moved[("lifting-blue", "0.5")] > 0.15
    assert moved[("lifting-blue", "0.5")] > 2 * moved[("staining-blue", "0.5")]


def test_a_palette_shot_is_the_same_for_any_thread_count_and_chunking_and_refuses_another_palette(tmp):
    for n in (1, 2, 3):
        img = square(64, 30, (0.3, 0.35, 0.75))
        img[20 + 4 * n:40, 10:50, :3] = (0.7, 0.4, 0.2)  # two colours: the mix's optics
        write_image(str(tmp / ("s.%04d.tif" % n)), img)
    common = ["-q", "--set", "stepsPerFrame=40", "--set", "pigments=french-ultramarine, burnt-umber, hansa-yellow",
              "--aov", "pigments"]
    runs = {"one": ["--threads", "1"], "two": ["--threads", "2"]}
    for name, extra in runs.items():
        rc, _, err = run(tmp / "s.#.tif", "-o", tmp / (name + ".#.exr"), *common, *extra)
        assert rc == 0, err
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "1", *common)
    assert rc == 0, err
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "3", "--resume", *common)
    assert rc == 0, err
    frames = {name: read_image(str(tmp / (name + ".0003.exr")))[0] for name in ("one", "two", "c")}
    assert np.array_equal(frames["one"], frames["two"])
    assert np.array_equal(frames["one"], frames["c"])
    _, spec = read_image(str(tmp / "one.0003.exr"))
    assert "pigments.burnt-umber.fixed" in spec.channelnames and "pigments.hansa-yellow.flow" in spec.channelnames
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "3", "--resume", "-q", "--set",
                     "stepsPerFrame=40", "--set", "pigments=cerulean-blue", "--aov", "pigments")
    assert rc == 78 and "pigments=french-ultramarine" in err and "cerulean-blue" in err, err


def test_an_exrs_pigment_channels_win_over_its_colour(tmp):
    # The colour says blue; the channels say burnt umber only, at amount 0.8 (premultiplied).
    size = 48
    img = np.zeros((size, size, 6), np.float32)
    img[12:36, 12:36, :3] = (0.2, 0.3, 0.8)
    img[12:36, 12:36, 3] = 1
    img[12:36, 12:36, 5] = 0.8
    names = ["R", "G", "B", "A", "pigment.french-ultramarine", "pigment.burnt-umber"]
    write_image(str(tmp / "p.exr"), img, dtype="float", channels=names)
    palette = "pigments=french-ultramarine, burnt-umber"
    rc, _, err = run(tmp / "p.exr", "-o", tmp / "o.#.exr", "--set", "simStepExit=1", "--set", palette, "--aov",
                     "pigments")
    assert rc == 0, err
    px, spec = read_image(str(tmp / "o.0001.exr"))
    deposited = [layer(px, spec, "pigments.%s.%s" % (p, k)) for p in ("french-ultramarine", "burnt-umber")
                 for k in ("fixed", "flow", "under")]
    assert max(d.max() for d in deposited[:3]) == 0  # no ultramarine: the channel said 0
    assert max(d.max() for d in deposited[3:]) > 0.1  # umber
    over_white = px[24, 24, :3] + (1 - px[24, 24, 3])
    assert over_white[0] > over_white[2]  # brown, not the frame's blue
    # A channel of a pigment the palette does not hold is named.
    img2 = img.copy()
    write_image(str(tmp / "q.exr"), img2, dtype="float",
                channels=["R", "G", "B", "A", "pigment.french-ultramarine", "pigment.hansa-yellow"])
    rc, _, err = run(tmp / "q.exr", "-o", tmp / "q.#.exr", "--set", "simStepExit=1", "--set", palette)
    assert rc != 0 and "pigment.hansa-yellow" in err and "q.exr" in err, err


INDIAN_RED = ((0.46, 1.07, 1.50), (1.28, 0.38, 0.21))  # Curtis' K, S: it scatters (opaque)
CERULEAN = ((1.52, 0.32, 0.25), (0.06, 0.26, 0.40))


def km_layer(amounts, pigments):
    """Kubelka-Munk R, T per channel of one layer holding `amounts` of `pigments`."""
    k = sum(a[..., None] * np.array(p[0]) for a, p in zip(amounts, pigments))
    s = sum(a[..., None] * np.array(p[1]) for a, p in zip(amounts, pigments))
    beta = np.sqrt(k * k + 2 * k * s)
    d = (s + k) * np.sinh(beta) + beta * np.cosh(beta)
    return s * np.sinh(beta) / d, beta / d


def test_a_wash_over_a_dried_one_glazes(tmp):
    # Indian red dried (frame 1), then cerulean over the lower half of it (frame 2),
    # dried; each the colour of 0.6 of its pigment (pigments that scatter, thick enough:
    # for clear or thin layers, stacked and mixed differ little).
    size = 64
    one = lambda pigment: (lambda r, t: r + t * t / (1 - r))(*km_layer([np.array(0.6)], (pigment,)))
    rose, blue = np.zeros((size, size, 4), np.float32), np.zeros((size, size, 4), np.float32)
    rose[8:56, 8:56, :3], rose[8:56, 8:56, 3] = one(INDIAN_RED), 1
    blue[30:60, 8:56, :3], blue[30:60, 8:56, 3] = one(CERULEAN), 1
    write_image(str(tmp / "g.0001.exr"), rose, dtype="float")  # (float: the colours exactly)
    write_image(str(tmp / "g.0002.exr"), blue, dtype="float")
    rc, _, err = run(tmp / "g.#.exr", "-o", tmp / "o.#.exr", "-q", "--set", "stepsPerFrame=3000", "--set",
                     "inputColorSpace=sRGB - Texture", "--set",
                     "pigments=indian-red, cerulean-blue", "--set", "outputColorSpace=sRGB - Texture",
                     "--set", "outputDataType=float",
                     "--aov", "pigments,water")
    assert rc == 0, err
    px, spec = read_image(str(tmp / "o.0002.exr"))
    assert layer(px, spec, "water.Y").max() == 0
    get = lambda p, k: layer(px, spec, "pigments.%s.%s" % (p, k))
    names = ("indian-red", "cerulean-blue")
    top = [get(p, "fixed") for p in names]
    under = [get(p, "under") for p in names]
    overlap = (slice(38, 50), slice(16, 48))
    assert under[0][overlap].mean() > 0.02 and top[1][overlap].mean() > 0.02  # red under, blue over
    assert under[1][overlap].max() < 0.05 * top[1][overlap].mean()  # (blue lies on top)
    r1, t1 = km_layer([a[overlap] for a in top], (INDIAN_RED, CERULEAN))
    r2, t2 = km_layer([a[overlap] for a in under], (INDIAN_RED, CERULEAN))
    r12 = r1 + t1 * t1 * r2 / (1 - r1 * r2)  # the wash over the layer under ...
    t12 = t1 * t2 / (1 - r1 * r2)
    on_paper = r12 + t12 * t12 / (1 - r12)  # ... on white paper
    mixed_r, mixed_t = km_layer([a[overlap] + b[overlap] for a, b in zip(top, under)], (INDIAN_RED, CERULEAN))
    mixed = mixed_r + mixed_t * mixed_t / (1 - mixed_r)
    shown = px[overlap][..., :3] + (1 - px[overlap][..., 3:4])
    assert np.abs(shown - on_paper).max() < 2e-3, np.abs(shown - on_paper).max()  # the two layers stacked
    print("glazed vs mixed: mean difference", np.abs(mixed - on_paper).mean(), [a[overlap].mean() for a in top + under])
    assert np.abs(mixed - on_paper).mean() > 0.01  # which is not the two mixed
