"""A drop of ink at the default settings on the default paper reads as ink on paper
(docs/look.md's statistics), dries in time, and keeps its tone."""
from conftest import DRY_BY, dried, drop, look_stats

WASH = (0.45, 0.5, 0.62)  # a diluted blue-grey ink


def test_a_drop_spreads_with_feathery_fronts_a_dark_rim_and_the_paper_in_it(tmp):
    covered = drop(tmp / "drop.tif", WASH).sum()
    D, water = dried(tmp, "drop", tmp / "drop.tif")
    s = look_stats.stain_stats(D)
    print(s)
    assert water.max() == 0, "still wet after %d steps" % DRY_BY
    assert s["area"] > 1.3 * covered  # it spread visibly
    assert s["boundary_dimension"] >= 1.15  # feathery fronts
    # The rim: a band darker than the inside (docs/look.md 1.15-1.6), made by the flow
    # that evaporation over the edge's band draws out (docs/model.md "Evaporation"),
    # with no near-black crust and no one-site line drawn round it...
    assert 1.15 <= s["edge_darkening"] <= 1.6
    assert s["crust"] <= 0.005
    assert s["outline"] <= 1.1
    # ...in the ink's own hue
    hue = look_stats.band_hue_angle(look_stats.read_over_white(str(tmp / "drop.0001.exr"))[0], D)
    print("band hue against the core's: %.2f degrees" % hue)
    assert hue <= 3.0
    assert s["texture"] >= 0.04  # the paper shows in the dried pigment


def test_any_shape_and_colour_reads_as_ink(tmp):
    for name, rgb, shape in (("square", WASH, "square"), ("sepia", (0.62, 0.42, 0.3), "disc")):
        drop(tmp / (name + ".tif"), rgb, shape=shape)
        D, water = dried(tmp, name, tmp / (name + ".tif"))
        s = look_stats.stain_stats(D)
        print(name, s)
        assert water.max() == 0
        # (a square's straight sides put its fronts at the foot of the band: over the
        # paper seeds 1-4 the thesis ink's 1.11-1.19, the default dyes' 1.11-1.18)
        assert s["boundary_dimension"] >= (1.13 if shape == "square" else 1.15), name
        assert 1.15 <= s["edge_darkening"] <= 1.6, name  # (see above)
        assert s["crust"] <= 0.005, name
        assert s["outline"] <= 1.1, name
        assert s["texture"] >= 0.04, name


def test_tone_is_kept_a_mid_tone_never_becomes_a_flat_saturated_fill(tmp):
    cores = []
    for grey in (0.75, 0.55, 0.35):
        name = "grey" + "abc"[len(cores)]
        drop(tmp / (name + ".tif"), (grey, grey, grey))
        D, _ = dried(tmp, name, tmp / (name + ".tif"))
        s = look_stats.stain_stats(D)
        print(name, s)
        assert s["texture"] >= 0.04, name  # not flat
        cores.append(s["core_density"])
    assert cores[0] < cores[1] < cores[2]  # darker in, darker out
    assert cores[1] < 0.9  # a mid-tone is not saturated
    assert cores[2] - cores[0] > 0.15  # and the tones stay apart


def test_a_drop_on_blank_paper_dries_round_the_lattice_does_not_show(tmp):
    """Isotropy (docs/look.md): on paper=blank nothing but the model shapes the stain; its
    radius' 4- and 8-fold harmonics (a square or octagonal lattice showing) at most 1 % of
    the mean radius, at two sizes and two inks."""
    for name, rgb, diameter in (("blue", WASH, 100), ("sepia", (0.62, 0.42, 0.3), 70)):
        drop(tmp / (name + ".tif"), rgb, diameter=diameter)
        D, _ = dried(tmp, name, tmp / (name + ".tif"), "paper=blank")  # (its shape is set: dry or not)
        h = look_stats.radius_harmonics(D)
        print(name, h)
        assert h["mean_radius"] > 0.6 * diameter  # it spread (the harmonics of a stain, not of the stamp)
        assert h["harmonic_4"] <= 0.01, name
        assert h["harmonic_8"] <= 0.01, name
