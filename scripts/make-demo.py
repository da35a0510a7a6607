#!/usr/bin/python3
"""Makes the demo shipped in sequences/demo: a tileable paper grain of fibres and a
short brush-stroke sequence (8-bit RGBA TIFF, LZW), deterministically from a seed;
and sequences/gallery/dab.tif, the input of the README gallery.

Run with Debian's python3 (python3-openimageio, python3-numpy):
    /usr/bin/python3 scripts/make-demo.py sequences/demo
"""
import math
import os
import sys

import numpy as np
import OpenImageIO as oiio

W, H = 720, 576          # PAL, as in the thesis
STAMP = "2026:01:01 00:00:00"  # a fixed TIFF DateTime, so the files come out byte-identical
GRAIN = 512              # the grain tile, seamless
FRAMES = 16              # stroke frames


def periodic_blur(img, sigma):
    """Gaussian blur on a torus (FFT), so the tile stays seamless."""
    ky = np.fft.fftfreq(img.shape[0])[:, None]
    kx = np.fft.fftfreq(img.shape[1])[None, :]
    g = np.exp(-2 * (math.pi * sigma) ** 2 * (kx * kx + ky * ky))
    return np.real(np.fft.ifft2(np.fft.fft2(img) * g))


def make_grain(rng):
    """Fibres: many thin curved strands splatted on a torus, over a cloudy base."""
    n = GRAIN
    fibres = np.zeros((n, n))
    for _ in range(2600):
        x, y = rng.uniform(0, n, 2)
        angle = rng.uniform(0, math.pi)
        bend = rng.normal(0, 0.02)
        length = rng.uniform(15, 70)
        strength = rng.uniform(0.3, 1.0)
        for t in np.arange(0, length, 0.5):
            angle += bend
            x += 0.5 * math.cos(angle)
            y += 0.5 * math.sin(angle)
            fibres[int(y) % n, int(x) % n] += strength
    fibres = periodic_blur(fibres, 0.7)
    clouds = periodic_blur(rng.normal(0, 1, (n, n)), 12)
    clouds = (clouds - clouds.min()) / (clouds.max() - clouds.min())
    grain = 0.55 * np.clip(fibres / np.percentile(fibres, 99.5), 0, 1) + 0.45 * clouds
    grain = (grain - grain.min()) / (grain.max() - grain.min())
    return grain.astype(np.float32)


def stroke_path(t):
    """A calligraphic S from upper left to lower right, t in [0, 1]."""
    x = 110 + 500 * t
    y = 300 + 150 * math.sin(2.6 * math.pi * t + 0.4) * (1 - 0.3 * t) - 40 * t
    return x, y


def brush_coverage(t1, radius):
    """Coverage of a round brush that has travelled the path from 0 to t1."""
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
    alpha = np.zeros((H, W), np.float32)
    for t in np.linspace(0, t1, max(2, int(300 * t1))):
        cx, cy = stroke_path(t)
        d = np.sqrt((xx - cx) ** 2 + (yy - cy) ** 2)
        alpha = np.maximum(alpha, np.clip(radius(t) - d + 0.5, 0, 1))
    return alpha


def stamp_segment(img, t0, t1, colour, radius):
    """Adds only what the brush newly covers between t0 and t1 (a frame is a stamp:
    paper already inked this stroke gets nothing twice)."""
    alpha = brush_coverage(t1, radius) - (brush_coverage(t0, radius) if t0 > 0 else 0)
    alpha = np.clip(alpha, 0, 1)
    for c in range(3):
        img[..., c] = np.where(alpha > 0, colour[c], img[..., c])
    img[..., 3] = np.maximum(img[..., 3], alpha)


def write_rgba8(path, img):
    spec = oiio.ImageSpec(W, H, 4, "uint8")
    spec.attribute("compression", "lzw")
    spec.attribute("DateTime", STAMP)
    spec.attribute("oiio:UnassociatedAlpha", 1)
    out = oiio.ImageOutput.create(path)
    if not out or not out.open(path, spec):
        sys.exit("make-demo: cannot write " + path + ": " + oiio.geterror())
    out.write_image(img)
    out.close()


def make_dab(path):
    """The gallery's input: one loaded brush dab, a little elongated, 256 x 256."""
    n = 256
    yy, xx = np.mgrid[0:n, 0:n].astype(np.float32)
    a = np.clip(28 - np.sqrt(((xx - 128) / 1.6) ** 2 + (yy - 128) ** 2) + 0.5, 0, 1)
    img = np.zeros((n, n, 4), np.float32)
    img[..., 0], img[..., 1], img[..., 2], img[..., 3] = 0.30, 0.36, 0.55, a
    spec = oiio.ImageSpec(n, n, 4, "uint8")
    spec.attribute("compression", "lzw")
    spec.attribute("DateTime", STAMP)
    spec.attribute("oiio:UnassociatedAlpha", 1)
    out = oiio.ImageOutput.create(path)
    out.open(path, spec)
    out.write_image(img)
    out.close()


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "sequences/demo"
    os.makedirs(folder, exist_ok=True)
    gallery = os.path.join(os.path.dirname(os.path.abspath(folder)), "gallery")
    os.makedirs(gallery, exist_ok=True)
    make_dab(os.path.join(gallery, "dab.tif"))
    rng = np.random.default_rng(20051)

    grain = make_grain(rng)
    spec = oiio.ImageSpec(GRAIN, GRAIN, 1, "uint8")
    spec.attribute("compression", "lzw")
    spec.attribute("DateTime", STAMP)
    out = oiio.ImageOutput.create(os.path.join(folder, "graintexture.tif"))
    out.open(os.path.join(folder, "graintexture.tif"), spec)
    out.write_image(grain)
    out.close()

    ink = (0.30, 0.36, 0.55)     # diluted indigo ink: dark enough to read, light enough
                                 # that darkened edges and flow patterns show
    sepia = (0.62, 0.30, 0.14)   # a second, warmer stroke over the wet first one
    for k in range(1, FRAMES + 1):
        img = np.zeros((H, W, 4), np.float32)
        if k <= 12:  # the brush travels along the S, thinning as it runs dry
            stamp_segment(img, (k - 1) / 12, k / 12, ink, lambda t: 22 - 12 * t)
        if k == 14 or k == 16:  # a dab of sepia crossing the wet stroke
            yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
            cx, cy = (330, 210) if k == 14 else (470, 380)
            a = np.clip(26 - np.sqrt((xx - cx) ** 2 + (yy - cy) ** 2) + 0.5, 0, 1)
            for c in range(3):
                img[..., c] = np.where(a > 0, sepia[c], img[..., c])
            img[..., 3] = a
        if not img[..., 3].any():
            continue  # a gap in the sequence: that step deposits nothing (thesis 4.2.1)
        write_rgba8(os.path.join(folder, "stroke_%02d.tif" % k), img)


if __name__ == "__main__":
    main()
