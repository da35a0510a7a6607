#!/usr/bin/python3
"""look_stats.py FRAME [options]: the look statistics of a frame of dried ink.

How a frame reads as ink on paper, in numbers (docs/look.md): the frame is put over
white paper and turned into a density D = 1 - luminance (linear light); the stain is
where D > 0.1 max(D). Then

  boundary dimension   box counting of the stain's 1-px boundary at boxes of 2..32 px
                       (1.0 for a smooth curve; feathery ink 1.15-1.35)
  isoperimetric ratio  boundary pixels^2 / (4 pi area) (1 for a disc; frayed: more)
  edge darkening       on the stain's body (opened by 4 px, so thin feathery fibres
                       do not count as rim): mean D of its outer 3-px band / mean D of
                       its core (eroded by 9 px)
  texture              std / mean of D in the core
  crust                share of the stain's sites whose optical density (-log10 of
                       the luminance over white) is over 3x the core's median: a
                       near-black outline, not a band (ink: at most 0.005)
  outline              mean D of the stain's outermost sites (its 1-px boundary inside
                       it) / mean D of the three sites inside them: a dark line drawn
                       round the stain rather than a band that fades in (ink: at most 1.1)
  coverage, area       how much of the frame the stain covers

and, with --stroke, the seams of a stroke laid down over frames (one segment per
frame): D along the stroke's centre line near each joint against the profile between
the joints (see seams()).

  scripts/look_stats.py out.0600.exr
  scripts/look_stats.py stroke.0400.exr --stroke 128 --joints 60,100,140,180 --json

EXR frames are premultiplied scene-linear (their colour space from --space, default
ACEScg); TIFF and PNG frames are 8/16-bit sRGB with unassociated alpha. Needs
OpenImageIO's Python module and NumPy (Debian: python3-openimageio python3-numpy).
"""
import argparse
import json
import math
import sys

import numpy as np

# Luminance weights (Y of the primaries with a D60/D65 white): ACEScg (AP1) and Rec.709.
LUMINANCE = {"acescg": (0.2722287, 0.6740818, 0.0536895), "rec709": (0.2126, 0.7152, 0.0722)}


def srgb_to_linear(v):
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def read_density(path, space="acescg"):
    """D = 1 - luminance of the frame over white, as a float64 array (h, w)."""
    over, weights = read_over_white(path, space)
    lum = over @ np.array(weights)
    return np.clip(1.0 - lum, 0.0, 1.0)


def read_over_white(path, space="acescg"):
    """The frame over white paper in linear light, (h, w, 3) float64, and the
    luminance weights of its primaries."""
    import OpenImageIO as oiio

    buf = oiio.ImageBuf(path)
    if buf.has_error:
        raise SystemExit("%s: %s" % (path, buf.geterror()))
    spec = buf.spec()
    px = buf.get_pixels(oiio.FLOAT).astype(np.float64)
    if px.ndim == 2:
        px = px[..., None]
    if spec.nchannels < 3:
        raise SystemExit("%s: needs RGB (found %d channels)" % (path, spec.nchannels))
    names = list(spec.channelnames)
    alpha = px[..., names.index("A")] if "A" in names else np.ones(px.shape[:2])
    rgb = px[..., :3]
    if path.lower().endswith(".exr"):
        over = rgb + (1.0 - alpha)[..., None]  # premultiplied over white
        weights = LUMINANCE[space]
    else:  # display-referred, straight alpha: to linear, then over white
        over = srgb_to_linear(np.clip(rgb, 0, 1)) * alpha[..., None] + (1.0 - alpha)[..., None]
        weights = LUMINANCE["rec709"]
    return over, weights


# Linear RGB to CIE XYZ, and each space's white (ACEScg: AP1 primaries, D60; Rec.709: D65).
TO_XYZ = {
    "acescg": (
        (0.6624542, 0.1340042, 0.1561877),
        (0.2722287, 0.6740818, 0.0536895),
        (-0.0055746, 0.0040607, 1.0103391),
    ),
    "rec709": ((0.4124564, 0.3575761, 0.1804375), (0.2126729, 0.7151522, 0.0721750), (0.0193339, 0.1191920, 0.9503041)),
}


def lab(rgb, space="acescg"):
    """CIE L*a*b* of linear RGB (..., 3) in `space`, relative to the space's own white
    (so white paper is L 100, a b 0 in either: a von Kries adaptation in XYZ)."""
    m = np.array(TO_XYZ[space])
    xyz = np.asarray(rgb, np.float64) @ m.T / m.sum(1)
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(np.maximum(xyz, 0)), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], -1)


def delta_e(rgb, srgb_reference, space="acescg"):
    """CIE76 colour difference of linear `rgb` in `space` from a display (sRGB) colour."""
    reference = lab(srgb_to_linear(np.asarray(srgb_reference, np.float64)), "rec709")
    return np.linalg.norm(lab(rgb, space) - reference, axis=-1)


def _shift_min(m, offsets):
    out = m.copy()
    h, w = m.shape
    padded = np.pad(m, 1, constant_values=False)
    for dy, dx in offsets:
        out &= padded[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
    return out


CROSS = [(-1, 0), (1, 0), (0, -1), (0, 1)]
SQUARE = CROSS + [(-1, -1), (-1, 1), (1, -1), (1, 1)]


def erode(mask, r):
    """Erosion by an octagon of radius r (cross and square steps alternated: a disc to
    within a pixel at these sizes)."""
    for i in range(r):
        mask = _shift_min(mask, CROSS if i % 2 == 0 else SQUARE)
    return mask


def dilate(mask, r):
    return ~erode(~mask, r)


def boundary(mask):
    """The stain's pixels with a 4-neighbour outside it."""
    return mask & ~_shift_min(mask, CROSS)


def box_mean(x, size=7):
    """The mean of each pixel's size x size box (the edge's values past the edge)."""
    r = size // 2
    c = np.pad(np.cumsum(np.cumsum(np.pad(x, r, mode="edge"), 0), 1), ((1, 0), (1, 0)))
    return (c[size:, size:] - c[:-size, size:] - c[size:, :-size] + c[:-size, :-size]) / size**2


def box_count_dimension(edge, sizes=(2, 4, 8, 16, 32)):
    """Minus the slope of log N(s) against log s, N the boxes of side s holding edge."""
    counts = []
    h, w = edge.shape
    for s in sizes:
        hh, ww = (h + s - 1) // s * s, (w + s - 1) // s * s
        padded = np.zeros((hh, ww), bool)
        padded[:h, :w] = edge
        boxes = padded.reshape(hh // s, s, ww // s, s).any(axis=(1, 3))
        counts.append(max(int(boxes.sum()), 1))
    slope = np.polyfit(np.log(sizes), np.log(counts), 1)[0]
    return -float(slope)


def stain_regions(D):
    """(stain, band, core) masks of a dried stain: the sites over a tenth of the peak
    density; the 3 sites inside its opened outline (edge darkening's band); the
    sites 9 further in."""
    stain = D > 0.1 * float(D.max())
    body = dilate(erode(stain, 4), 4) & stain
    return stain, body & ~erode(body, 3), erode(body, 9)


def band_hue_angle(over, D):
    """The angle, in degrees, between the hues of the stain's band and of its core: the
    directions of their mean optical densities per primary (-log10 of the light the
    ink lets through over white). 0 when the rim darkens in the core's own hue."""
    _, band, core = stain_regions(D)
    od = -np.log10(np.clip(over, 1e-4, 1.0))
    a, b = od[band].mean(axis=0), od[core].mean(axis=0)
    cos = float(a @ b) / float(np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(min(1.0, cos)))


def stain_stats(D):
    """The statistics of one dried stain (docs/look.md), as a dict."""
    peak = float(D.max())
    if peak <= 0:
        return {"area": 0}
    stain, band, core = stain_regions(D)
    edge = boundary(stain)
    area = int(stain.sum())
    stats = {
        "area": area,
        "coverage": area / D.size,
        "max_density": peak,
        "boundary_dimension": box_count_dimension(edge),
        "isoperimetric_ratio": float(edge.sum()) ** 2 / (4 * math.pi * area),
    }
    if core.any() and band.any():
        core_mean = float(D[core].mean())
        stats["edge_darkening"] = float(D[band].mean()) / core_mean
        stats["texture"] = float(D[core].std()) / core_mean
        stats["core_density"] = core_mean
        od = -np.log10(np.clip(1.0 - D, 1e-4, 1.0))
        stats["crust"] = float((od[stain] > 3 * np.median(od[core])).mean())
        inside = erode(stain, 1)
        behind = inside & ~erode(stain, 4)
        if behind.any():
            stats["outline"] = float(D[stain & ~inside].mean()) / float(D[behind].mean())
    return stats


def radius_harmonics(D, folds=(4, 8), bins=180):
    """Isotropy (docs/look.md): the stain's radius r(theta) from its centre of mass (the
    farthest boundary site in each of `bins` sectors), and the amplitude of its n-fold
    harmonics over the mean radius. A lattice that shows makes a stain squarish (4) or
    octagonal (8)."""
    stain = D > 0.1 * float(D.max())
    yy, xx = np.nonzero(stain)
    cy, cx = yy.mean(), xx.mean()
    ey, ex = np.nonzero(boundary(stain))
    sector = ((np.arctan2(ey - cy, ex - cx) + math.pi) / (2 * math.pi) * bins).astype(int) % bins
    radius = np.hypot(ey - cy, ex - cx)
    r = np.full(bins, np.nan)
    for b in range(bins):
        if (sector == b).any():
            r[b] = radius[sector == b].max()
    r = np.where(np.isnan(r), np.nanmean(r), r)
    spectrum = np.fft.rfft(r) / bins
    out = {"mean_radius": float(r.mean())}
    for n in folds:
        out["harmonic_%d" % n] = float(2 * abs(spectrum[n]) / r.mean())
    return out


def seams(D, row, joints, half_width=4, trend=8, window=2):
    """Seams of a horizontal stroke whose frames joined at the given columns.

    The profile P(x) is the mean D over rows row-half_width .. row+half_width (a seam
    runs across the stroke); R(x) = P(x) / (mean of P over x-trend .. x+trend) - 1 is
    what is left of it after the stroke's slow changes. A seam is a narrow dip or ridge
    at a joint: `joint_deviation` is the mean over the inner joints of the largest |R|
    within `window` sites of the joint, `between_deviation` the same largest |R| around
    every position at least 3 windows from a joint (the paper's own variation along
    the line), and `seam_ratio` the first over the second (about 1: no seam)."""
    P = D[max(0, row - half_width) : row + half_width + 1].mean(axis=0)
    joints = sorted(joints)
    if len(joints) < 2:
        raise SystemExit("--joints needs at least two columns")
    kernel = np.ones(2 * trend + 1) / (2 * trend + 1)
    T = np.convolve(P, kernel, mode="same")
    R = np.where(T > 0, P / np.where(T > 0, T, 1) - 1, 0)

    def largest(x):
        return float(np.abs(R[max(0, x - window) : x + window + 1]).max())

    inner = joints[1:-1] if len(joints) > 2 else joints
    lo, hi = joints[0], joints[-1]
    between = [largest(x) for x in range(lo, hi + 1) if min(abs(x - j) for j in joints) >= 3 * window + 1]
    jd = float(np.mean([largest(x) for x in inner]))
    bd = float(np.mean(between)) if between else float("nan")
    return {"joint_deviation": jd, "between_deviation": bd, "seam_ratio": jd / bd if bd > 0 else float("inf")}


TARGETS = {  # docs/look.md: what ink on absorbent paper shows
    "boundary_dimension": ">= 1.15",
    "edge_darkening": "1.15 - 1.6",
    "band_hue_degrees": "<= 3",
    "texture": ">= 0.04",
    "seam_ratio": "<= 1.5",
    "crust": "<= 0.005",
    "outline": "<= 1.1",
    "harmonic_4": "<= 0.01",
    "harmonic_8": "<= 0.01",
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("frame")
    ap.add_argument("--space", default="acescg", choices=sorted(LUMINANCE), help="an EXR frame's primaries")
    ap.add_argument("--stroke", type=int, metavar="ROW", help="centre row of a horizontal stroke")
    ap.add_argument("--joints", help="columns where consecutive frames' stamps joined (comma separated)")
    ap.add_argument("--harmonics", action="store_true", help="the radius' 4- and 8-fold harmonics (isotropy)")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = ap.parse_args(argv)
    over, weights = read_over_white(args.frame, args.space)
    D = np.clip(1.0 - over @ np.array(weights), 0.0, 1.0)
    stats = stain_stats(D)
    if "edge_darkening" in stats:
        stats["band_hue_degrees"] = band_hue_angle(over, D)
    if args.stroke is not None:
        if not args.joints:
            ap.error("--stroke needs --joints")
        stats.update(seams(D, args.stroke, [int(v) for v in args.joints.split(",")]))
    if args.harmonics:
        stats.update(radius_harmonics(D))
    if args.json:
        json.dump(stats, sys.stdout)
        print()
        return 0
    for key, value in stats.items():
        shown = "%.4g" % value if isinstance(value, float) else str(value)
        target = TARGETS.get(key)
        print("%-20s %10s%s" % (key, shown, "   (ink: %s)" % target if target else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
