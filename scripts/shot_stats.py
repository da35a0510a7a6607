#!/usr/bin/python3
"""The look of a moving shot in numbers (docs/motion.md, "How a moving shot reads"):
inside each object of a render (its IndexOB region), frame by frame, what the ink adds
to the render, whether it has a rim, how ragged its silhouette is, how much of it is
crust, and how much it flickers along the motion.

    scripts/shot_stats.py RENDER.#.exr INK.#.exr [--first 8] [--last N]
        [--index ViewLayer.IndexOB.X] [--combined ViewLayer.Combined] [--vector ViewLayer.Vector]

RENDER is Blender's multilayer EXR (Combined, IndexOB, Vector: tests/blender/scene.py
writes them), INK inkplay's frames of it. Prints one line of statistics, the means over
the objects and frames from --first on:

- structure: the std of a 7-site high-pass of (the ink's density - the render's) inside
  each object eroded by 2 sites, over the ink's mean density there;
- band: the ink's density in the 3 sites inside the silhouette over its interior (6 in),
  divided by the render's same ratio (above 1: a rim the render does not have);
- boundary_dimension: the box-counting dimension of the ink's silhouette (over a tenth of
  its peak within 8 sites of the object);
- crust: the share of that silhouette's sites over three times the interior's median
  optical density;
- flicker: the mean frame-to-frame change of the ink's density inside the objects,
  each site compared with where the Vector pass says it was, less the render's own.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import look_stats  # noqa: E402


def frame_path(pattern, n):
    return pattern.replace("#", "%04d" % n)


def read_channels(path, names):
    import OpenImageIO as oiio

    buf = oiio.ImageBuf(path)
    if buf.has_error:
        raise SystemExit("%s: %s" % (path, buf.geterror()))
    have = list(buf.spec().channelnames)
    missing = [n for n in names if n not in have]
    if missing:
        raise SystemExit("%s: has no channel %s" % (path, ", ".join(missing)))
    px = buf.get_pixels(oiio.FLOAT)
    return px[..., [have.index(n) for n in names]].astype(np.float64)


def shot_stats(render, ink, first, last, index, combined, vector):
    sums = {k: [] for k in ("structure", "band", "boundary_dimension", "crust", "flicker")}
    before = None
    for n in range(first, last + 1):
        c = read_channels(frame_path(render, n), [combined + ".R", combined + ".G", combined + ".B", combined + ".A",
                                                  index, vector + ".X", vector + ".Y"])
        over = c[..., :3] + (1.0 - c[..., 3:4])  # Combined is premultiplied
        rendered = 1.0 - over @ np.array(look_stats.LUMINANCE["rec709"])
        inked = look_stats.read_density(frame_path(ink, n))
        od = -np.log10(np.clip(1.0 - inked, 1e-4, 1.0))
        h, w = inked.shape
        yy, xx = np.mgrid[0:h, 0:w]
        # Blender's vectors: X, Y = previous position - this one, pixels, y up
        was_x = np.clip(xx + np.round(c[..., 5]).astype(int), 0, w - 1)
        was_y = np.clip(yy - np.round(c[..., 6]).astype(int), 0, h - 1)
        ids = c[..., 4]
        for ob in np.unique(ids[ids > 0]):
            region = ids == ob
            inner, interior = look_stats.erode(region, 2), look_stats.erode(region, 6)
            if interior.sum() < 30:
                continue
            added = inked - rendered
            sums["structure"].append(np.std((added - look_stats.box_mean(added))[inner]) / inked[inner].mean())
            band = region & ~look_stats.erode(region, 3)
            sums["band"].append((inked[band].mean() / inked[interior].mean())
                                / (rendered[band].mean() / rendered[interior].mean()))
            near = look_stats.dilate(region, 8)
            silhouette = near & (inked > 0.1 * inked[near].max())
            sums["boundary_dimension"].append(look_stats.box_count_dimension(look_stats.boundary(silhouette),
                                                                             sizes=(2, 4, 8, 16)))
            sums["crust"].append(float((od[silhouette] > 3 * np.median(od[interior])).mean()))
            if before is not None:
                ink_before, render_before = before
                sums["flicker"].append(np.abs(inked - ink_before[was_y, was_x])[inner].mean()
                                       - np.abs(rendered - render_before[was_y, was_x])[inner].mean())
        before = (inked, rendered)
    return {k: float(np.mean(v)) if v else float("nan") for k, v in sums.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("render")
    ap.add_argument("ink")
    ap.add_argument("--first", type=int, default=8)
    ap.add_argument("--last", type=int, default=0, help="0: the last frame of INK")
    ap.add_argument("--index", default="ViewLayer.IndexOB.X")
    ap.add_argument("--combined", default="ViewLayer.Combined")
    ap.add_argument("--vector", default="ViewLayer.Vector")
    a = ap.parse_args(argv)
    last = a.last
    if last == 0:
        last = a.first
        while os.path.exists(frame_path(a.ink, last + 1)):
            last += 1
    stats = shot_stats(a.render, a.ink, a.first, last, a.index, a.combined, a.vector)
    print("  ".join("%s %.4f" % kv for kv in stats.items()))
    return stats


if __name__ == "__main__":
    main()
