"""Art direction (docs/art-direction.md): parameters per site from maps, Cryptomatte
objects and mattes, on files a generator here writes by the Cryptomatte 1.1 spec and
on frames Blender itself rendered (tests/blender/scene.py)."""
import struct

import numpy as np
import OpenImageIO as oiio
import pytest

from conftest import render_blender, disc, read_image, run, write_image

FLOAT = ["--set", "outputDataType=float", "-q"]


def channel(path, name):
    px, spec = read_image(str(path))
    return px[..., list(spec.channelnames).index(name)]


def band(w=160, h=60, y0=24, y1=36):
    """A stroke across the whole frame (no ends to spread from)."""
    rgba = np.zeros((h, w, 4), np.float32)
    rgba[y0:y1, :, :3] = (0.3, 0.35, 0.5)
    rgba[y0:y1, :, 3] = 1
    return rgba


def write_with(path, rgba, extra):
    """rgba and more channels {name: plane}, float."""
    names = ["R", "G", "B", "A", *extra]
    px = np.concatenate([rgba, *[np.asarray(p, np.float32)[..., None] for p in extra.values()]], -1)
    write_image(str(path), px, dtype="float", channels=names, premultiply=True)


def spread_by_band(alpha, bands):
    """Rows the ink reached in each of `bands` vertical strips (the canvas' sides left out)."""
    h, w = alpha.shape
    cols = np.array_split(np.arange(8, w - 8), bands)
    return [float((alpha[:, c] > 0.05).sum()) / len(c) for c in cols]


def test_a_ramp_map_gives_a_monotone_response_across_the_frame(tmp):
    w, h = 160, 90
    ramp = np.tile(np.linspace(0, 1, w, dtype=np.float32), (h, 1))
    write_with(tmp / "ramp.exr", band(w, h, 39, 51), {"ctrl.R": ramp})
    rc, _, err = run(tmp / "ramp.exr", "-o", tmp / "out.exr", "--set", "simStepExit=400",
                     "--map", "waterAmount=ctrl.R:0.3:2.5", "--set", "outputDataType=float")
    assert rc == 0, err
    assert "art direction: waterAmount from channel ctrl.R of the input frames: 0.3 at 0 .. 2.5 at 1" in err, err
    spread = spread_by_band(channel(tmp / "out.exr", "A"), 6)
    assert all(b > a for a, b in zip(spread, spread[1:])), spread
    assert spread[-1] > 1.8 * spread[0], spread
    # Drier paper where the map says: evaporation up across the frame, the ink spreads less.
    rc, _, err = run(tmp / "ramp.exr", "-o", tmp / "dry.exr", "--set", "simStepExit=400",
                     "--map", "epsilonS=ctrl.R:0:0.01", *FLOAT)
    assert rc == 0, err
    spread = spread_by_band(channel(tmp / "dry.exr", "A"), 6)
    assert all(b < a + 0.5 for a, b in zip(spread, spread[1:])), spread
    assert spread[-1] < 0.75 * spread[0], spread


def test_a_constant_map_gives_the_bits_of_the_plain_parameter(tmp):
    ones = np.ones((60, 160), np.float32)
    write_with(tmp / "c.exr", band(), {"ctrl.R": ones, "ctrl.G": 0 * ones})
    plain = ["--set", "simStepExit=120", "--set", "waterAmount=3", "--set", "epsilonS=0.002", "--set", "lambda=0.7"]
    assert run(tmp / "c.exr", "-o", tmp / "plain.exr", *plain, *FLOAT)[0] == 0
    rc, _, err = run(tmp / "c.exr", "-o", tmp / "mapped.exr", *plain, "--map", "waterAmount=ctrl.R:0.5:3",
                     "--map", "epsilonS=ctrl.R:0:0.002", "--map", "lambda=ctrl.G:0.7:1", "--map",
                     "epsilonB=ctrl.R:0:0.02", "--map", "glueAmount=ctrl.G:0.3:1", "--map",
                     "speedScale=ctrl.R:1:1.85", "--map", "omega=ctrl.G:1.3:1.9", *FLOAT)
    assert rc == 0, err
    assert np.array_equal(read_image(str(tmp / "plain.exr"))[0], read_image(str(tmp / "mapped.exr"))[0])


def test_a_map_from_a_separate_sequence_and_a_depth_range(tmp):
    w, h = 160, 90
    for n in (1, 2):
        write_with(tmp / ("in.%04d.exr" % n), band(w, h, 39, 51),
                   {"Z": np.tile(np.linspace(2, 30, w, dtype=np.float32), (h, 1))})
        write_image(str(tmp / ("ctrl.%04d.exr" % n)),
                    np.tile(np.linspace(0, 1, w, dtype=np.float32), (h, 1))[..., None].repeat(3, -1), dtype="float",
                    channels=["R", "G", "B"])
    rc, _, err = run(tmp / "in.#.exr", "-o", tmp / "seq.#.exr", "--set", "stepsPerFrame=200",
                     "--map", "waterAmount=" + str(tmp / "ctrl.#.exr") + ":R:0.3:2.5", "--set", "outputDataType=float")
    assert rc == 0, err
    assert "waterAmount from channel R of " + str(tmp / "ctrl.#.exr") in err, err
    spread = spread_by_band(channel(tmp / "seq.0002.exr", "A"), 5)
    assert all(b > a for a, b in zip(spread, spread[1:])), spread
    # Depth: near (2) wet, far (30) dry; from and to name the channel's values.
    rc, _, err = run(tmp / "in.#.exr", "-o", tmp / "z.#.exr", "--set", "stepsPerFrame=10", "--aov", "direction",
                     "--map", "epsilonS=Z:0:0.01:2:30", "--frames", "1", *FLOAT)
    assert rc == 0, err
    e = channel(tmp / "z.0001.exr", "direction.epsilonS")
    expected = np.clip((np.linspace(2, 30, w) - 2) / 28, 0, 1) * 0.01
    assert np.allclose(e[30], expected, atol=1e-6), (e[30, :5], expected[:5])


def test_an_unknown_channel_or_parameter_is_an_error_naming_it(tmp):
    write_with(tmp / "c.exr", band(), {"ctrl.R": np.ones((60, 160), np.float32)})
    rc, _, err = run(tmp / "c.exr", "-o", tmp / "o.exr", "--map", "waterAmount=ctrl.G:0.5:4")
    assert rc == 65 and "c.exr: no channel 'ctrl.G'" in err and "ctrl.R" in err, err
    rc, _, err = run(tmp / "c.exr", "-o", tmp / "o.exr", "--map", "q2=ctrl.R:0.1:0.2")
    assert rc == 78 and "q2 takes no value per site" in err, err
    rc, _, err = run(tmp / "c.exr", "-o", tmp / "o.exr", "--map", "waterAmount=ctrl.R:0.5:40")
    assert rc == 78 and "40 is outside [0, 10]" in err, err
    nan = np.ones((60, 160), np.float32)
    nan[7, 11] = np.nan
    write_with(tmp / "nan.exr", band(), {"ctrl.R": nan})
    rc, _, err = run(tmp / "nan.exr", "-o", tmp / "o.exr", "--map", "waterAmount=ctrl.R:0.5:4")
    assert rc == 65 and "nan.exr: pixel (11, 7) channel ctrl.R is nan" in err, err  # (the reader refuses it)


# --- Cryptomatte, written by the spec ----------------------------------------------

def murmur3_32(data, seed=0):
    """MurmurHash3_x86_32 (Appleby), as the Cryptomatte spec hashes names: written here
    from the algorithm, independent of the C++ one."""
    data = data.encode()
    c1, c2, mask = 0xCC9E2D51, 0x1B873593, 0xFFFFFFFF
    rotl = lambda x, r: ((x << r) | (x >> (32 - r))) & mask
    h = seed
    n = len(data) // 4
    for i in range(n):
        k = struct.unpack_from("<I", data, 4 * i)[0]
        k = rotl((k * c1) & mask, 15) * c2 & mask
        h = (rotl(h ^ k, 13) * 5 + 0xE6546B64) & mask
    k = 0
    tail = data[4 * n:]
    for i in reversed(range(len(tail))):
        k = (k << 8) | tail[i]
    if tail:
        h ^= rotl((k * c1) & mask, 15) * c2 & mask
    h ^= len(data)
    h ^= h >> 16
    h = (h * 0x85EBCA6B) & mask
    h ^= h >> 13
    h = (h * 0xC2B2AE35) & mask
    return h ^ (h >> 16)


def id_float(h):
    exponent = (h >> 23) & 255
    if exponent in (0, 255):
        h ^= 1 << 23
    return struct.unpack("<f", struct.pack("<I", h))[0]


def write_cryptomatte(path, objects, w=120, h=60, manifest=True, header=None):
    """A frame whose ink is every object, and its Cryptomatte CryptoObject: ranks
    sorted by coverage, two ranks per layer, the manifest, by spec 1.1."""
    names = list(objects)
    cover = np.stack([objects[n] for n in names])  # (objects, h, w)
    order = np.argsort(-cover, axis=0)
    ranks = max(2, len(names))
    layers = (ranks + 1) // 2
    ids = np.array([id_float(murmur3_32(n)) for n in names], np.float32)
    rank_id = np.zeros((2 * layers, h, w), np.float32)
    rank_cover = np.zeros((2 * layers, h, w), np.float32)
    for r in range(len(names)):
        rank_id[r] = ids[order[r]]
        rank_cover[r] = np.take_along_axis(cover, order[r][None], 0)[0]
    alpha = np.clip(cover.sum(0), 0, 1)
    chans = ["R", "G", "B", "A"]
    planes = [0.3 * alpha, 0.35 * alpha, 0.5 * alpha, alpha]
    for layer in range(layers):
        for k, c in zip((2 * layer, 2 * layer + 1), (("r", "g"), ("b", "a"))):
            chans += ["CryptoObject%02d.%s" % (layer, c[0]), "CryptoObject%02d.%s" % (layer, c[1])]
            planes += [rank_id[k], rank_cover[k]]
    spec = oiio.ImageSpec(w, h, len(chans), oiio.FLOAT)
    spec.channelnames = tuple(chans)
    spec.alpha_channel = 3
    key = "%08x" % murmur3_32("CryptoObject")
    attrs = {"name": "CryptoObject", "hash": "MurmurHash3_32", "conversion": "uint32_to_float32"}
    if manifest:
        attrs["manifest"] = "{" + ",".join('"%s":"%08x"' % (n, murmur3_32(n)) for n in names) + "}"
    attrs.update(header or {})
    for field, value in attrs.items():
        if value is not None:
            spec.attribute("cryptomatte/%s/%s" % (key[:7], field), value)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec)
    assert out.write_image(np.stack(planes, -1).astype(np.float32))
    out.close()


def two_objects(w=120, h=60):
    """A disc and a box that touch, with antialiased (fractional) edges."""
    hero = disc(w, h, 36, 30, 14)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    box = np.clip(np.minimum(np.minimum(xx - 54.3, 100.7 - xx), np.minimum(yy - 14.6, 46.2 - yy)) + 0.5, 0, 1)
    box = np.minimum(box, 1 - hero)
    return {"hero_disc": hero.astype(np.float32), "prop_box": box.astype(np.float32)}


def test_the_decoded_matte_is_the_coverage_the_generator_wrote_and_water_differs_per_object(tmp):
    objects = two_objects()
    write_cryptomatte(tmp / "crypto.exr", objects)
    base, inside = 0.001, 0.02
    for pattern, name in (("hero_disc", "hero_disc"), ("hero*", "hero_disc"), ("*box", "prop_box")):
        rc, _, err = run(tmp / "crypto.exr", "-o", tmp / "m.exr", "--set", "simStepExit=1", "--aov", "direction",
                         "--set", "epsilonS=%g" % base, "--set", "object epsilonS=%s,%g" % (pattern, inside), *FLOAT)
        assert rc == 0, err
        decoded = (channel(tmp / "m.exr", "direction.epsilonS") - base) / (inside - base)
        assert np.abs(decoded - objects[name]).max() < 1e-3, pattern  # (half a half-float step at 1)
        assert ((objects[name] > 0) & (objects[name] < 1)).sum() > 20  # there were soft edges to get right
    # Without the manifest a plain name still finds its object (its hash).
    write_cryptomatte(tmp / "bare.exr", objects, manifest=False)
    rc, _, err = run(tmp / "bare.exr", "-o", tmp / "b.exr", "--set", "simStepExit=1", "--aov", "direction",
                     "--set", "object epsilonS=prop_box,%g" % inside, *FLOAT)
    assert rc == 0, err
    decoded = (channel(tmp / "b.exr", "direction.epsilonS") - 0.001) / (inside - 0.001)
    assert np.abs(decoded - objects["prop_box"]).max() < 1e-3
    # Per-object water: the hero bleeds, the box barely does.
    rc, _, err = run(tmp / "crypto.exr", "-o", tmp / "w.exr", "--set", "simStepExit=300",
                     "--set", "object waterAmount=hero*,4,prop_box,0.4", *FLOAT)
    assert rc == 0, err
    a = channel(tmp / "w.exr", "A")
    grown = lambda m: ((a > 0.05) & (m < 0.01)).sum() / (m > 0.5).sum()  # ink outside the object per area
    hero_ring = disc(120, 60, 36, 30, 20) * (1 - objects["prop_box"])
    box_ring = np.clip(1 - disc(120, 60, 36, 30, 18), 0, 1)
    assert ((a > 0.05) & (hero_ring > 0) & (objects["hero_disc"] < 0.01)).sum() > \
        2 * ((a > 0.05) & (box_ring > 0) & (objects["prop_box"] < 0.01) & (np.mgrid[0:60, 0:120][1] > 56)).sum()


def test_a_broken_cryptomatte_is_named_and_a_name_that_matches_nothing_is_warned_about(tmp):
    objects = two_objects()
    args = ["--set", "simStepExit=1", "--set", "object waterAmount=hero*,3"]
    write_cryptomatte(tmp / "nohash.exr", objects, header={"hash": None})
    rc, _, err = run(tmp / "nohash.exr", "-o", tmp / "o.exr", *args)
    assert rc == 65 and "nohash.exr: cryptomatte/" in err and "/hash is missing" in err, err
    write_cryptomatte(tmp / "wrong.exr", objects, header={"manifest": '{"hero_disc":"00000001"}'})
    rc, _, err = run(tmp / "wrong.exr", "-o", tmp / "o.exr", *args)
    assert rc == 65 and "does not match the names" in err, err
    write_cryptomatte(tmp / "ok.exr", objects)
    rc, _, err = run(tmp / "ok.exr", "-o", tmp / "o.exr", "--set", "simStepExit=1",
                     "--set", "object waterAmount=villain*,3")
    assert rc == 0 and "no object of the Cryptomatte CryptoObject is named 'villain*'" in err, err
    rc, _, err = run(tmp / "ok.exr", "-o", tmp / "o.exr", *args, "--set", "cryptomatte=CryptoMaterial")
    assert rc == 65 and "no Cryptomatte named 'CryptoMaterial'" in err and "it has CryptoObject" in err, err


def test_a_matte_channel_sets_a_value_inside_it(tmp):
    hero = disc(160, 60, 50, 30, 12).astype(np.float32)
    write_with(tmp / "m.exr", band(), {"alpha2.A": hero})
    rc, _, err = run(tmp / "m.exr", "-o", tmp / "o.exr", "--set", "simStepExit=1", "--aov", "direction",
                     "--set", "matte lambda=alpha2.A,0.9", *FLOAT)
    assert rc == 0, err
    lam = channel(tmp / "o.exr", "direction.lambda")
    assert np.allclose(lam, 0.5 + hero * 0.4, atol=1e-6)


def test_directed_shots_give_the_same_bits_for_any_thread_count_and_in_resumed_chunks(tmp):
    w, h = 120, 60
    for n in range(1, 5):
        ramp = np.tile(np.linspace(0, 1, w, dtype=np.float32) ** (1 + 0.3 * n), (h, 1))
        write_with(tmp / ("d.%04d.exr" % n), band(w, h), {"ctrl.R": ramp})
    common = ["--set", "stepsPerFrame=12", "--map", "epsilonS=ctrl.R:0:0.01", "--map", "lambda=ctrl.R:0.3:1",
              *FLOAT]
    assert run(tmp / "d.#.exr", "-o", tmp / "one.#.exr", "--threads", "1", *common)[0] == 0
    assert run(tmp / "d.#.exr", "-o", tmp / "two.#.exr", "--threads", "2", *common)[0] == 0
    rc, _, err = run(tmp / "d.#.exr", "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "5", *common)
    assert rc == 0, err
    rc, _, err = run(tmp / "d.#.exr", "-o", tmp / "c.#.exr", "--frames", "3-4", "--resume", "--checkpoint-every",
                     "5", *common)
    assert rc == 0, err
    for n in range(1, 5):
        one = read_image(str(tmp / ("one.%04d.exr" % n)))[0]
        assert np.array_equal(one, read_image(str(tmp / ("two.%04d.exr" % n)))[0]), n
        assert np.array_equal(one, read_image(str(tmp / ("c.%04d.exr" % n)))[0]), n


# --- Checked against a real renderer -------------------------------------------------

@pytest.fixture(scope="module")
def blender_shot(tmp_path_factory):
    return render_blender(tmp_path_factory.mktemp("blender_direction"), 2)


def test_blenders_cryptomatte_and_depth_are_decoded_and_used(blender_shot, tmp):
    shot = blender_shot / "shot.0002.exr"
    rc, _, err = run(shot, "-o", tmp / "d.exr", "--set", "simStepExit=1", "--aov", "direction",
                     "--set", "epsilonS=0.001", "--set", "object epsilonS=hero_sphere,0.011",
                     "--map", "epsilonB=Depth.Z:0:0.04:5:15", "--set", "outputDataType=float")
    assert rc == 0, err
    assert "objects 'hero_sphere' of the Cryptomatte CryptoObject" in err, err
    coverage = (channel(tmp / "d.exr", "direction.epsilonS") - 0.001) / 0.01
    index = channel(shot, "ViewLayer.IndexOB.X")  # Blender's own object index: 1 is the sphere
    inside, outside = index == 1, (index != 1)
    # Pixels two or more from the sphere's edge in Blender's own index pass (Cycles
    # filters Cryptomatte's coverage over about 1.5 px) are fully covered, or not at all;
    # the edge between is antialiased.
    def grow(mask, n):
        for _ in range(n):
            mask = mask | np.roll(mask, 1, 0) | np.roll(mask, -1, 0) | np.roll(mask, 1, 1) | np.roll(mask, -1, 1)
        return mask
    core, far = ~grow(outside, 2), ~grow(inside, 2)
    assert core.sum() > 50 and np.abs(coverage[core] - 1).max() < 1e-3, np.abs(coverage[core] - 1).max()
    assert np.abs(coverage[far]).max() < 1e-3, np.abs(coverage[far]).max()
    edge = ~core & ~far
    assert ((coverage[edge] > 0.02) & (coverage[edge] < 0.98)).sum() > 10  # antialiased
    z = channel(shot, "ViewLayer.Depth.Z")
    expected = np.clip((z - 5) / 10, 0, 1) * 0.04
    assert np.allclose(channel(tmp / "d.exr", "direction.epsilonB"), expected, atol=1e-6)
    # Used: more water in the sphere makes it bleed further than the same shot without.
    for name, extra in (("plain", []), ("wet", ["--set", "object waterAmount=hero_sphere,6"])):
        rc, _, err = run(blender_shot / "shot.#.exr", "-o", tmp / (name + ".#.exr"), "--frames", "2",
                         "--set", "stepsPerFrame=250", *extra, *FLOAT)
        assert rc == 0, err
    ring = grow(inside, 32) & far & (index == 0)  # the background around the sphere
    grown = lambda f: ((channel(tmp / f, "A") > 0.05) & ring).sum()  # (32 px: neither fills it)
    assert grown("wet.0002.exr") > 1.2 * grown("plain.0002.exr") + 50, (grown("wet.0002.exr"), grown("plain.0002.exr"))
