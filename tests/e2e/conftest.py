"""Shared helpers for the end-to-end tests: they run the real inkplay binary
(INKPLAY, set by CTest) on image files written here with OpenImageIO."""
import os
import shutil
import subprocess

import numpy as np
import OpenImageIO as oiio
import pytest

INKPLAY = os.environ.get("INKPLAY", os.path.join(os.path.dirname(__file__), "../../build/inkplay"))
SOURCE = os.environ.get("INKPLAY_SOURCE", os.path.join(os.path.dirname(__file__), "../.."))


def run(*args, cwd=None, timeout=300, binary=None):
    """Runs inkplay; returns (exit code, stdout, stderr)."""
    p = subprocess.run([binary or INKPLAY, *map(str, args)], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout, stdin=subprocess.DEVNULL)
    assert p.returncode >= 0, "inkplay died of signal %d: %s" % (-p.returncode, p.stderr)
    return p.returncode, p.stdout, p.stderr


def disc(w, h, cx, cy, r):
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    return np.clip(r - np.sqrt((xx - cx) ** 2 + (yy - cy) ** 2) + 0.5, 0, 1)


def stroke_rgba(w=48, h=40, cx=20, cy=18, r=7, rgb=(0.3, 0.36, 0.55)):
    img = np.zeros((h, w, 4), np.float32)
    a = disc(w, h, cx, cy, r)
    for c in range(3):
        img[..., c] = np.where(a > 0, rgb[c], 0)
    img[..., 3] = a
    return img


def write_image(path, pixels, dtype="uint8", compression="none", channels=None, unassociated=True,
                premultiply=False, extra=None):
    """Writes an image with OIIO. For EXR, colour is premultiplied as the format wants."""
    pixels = np.asarray(pixels, np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    h, w, n = pixels.shape
    spec = oiio.ImageSpec(w, h, n, dtype)
    if channels:
        spec.channelnames = channels
    spec.attribute("compression", compression)
    if path.endswith(".tif") and unassociated and n == 4:
        spec.attribute("oiio:UnassociatedAlpha", 1)
    if path.endswith(".tif"):
        spec.attribute("tiff:write_exif", 0)
    for k, v in (extra or {}).items():
        spec.attribute(k, v)
    if premultiply:
        pixels = pixels.copy()
        pixels[..., :3] *= pixels[..., 3:4]
    out = oiio.ImageOutput.create(path)
    assert out and out.open(path, spec), oiio.geterror()
    assert out.write_image(pixels), out.geterror()
    out.close()
    return path


def read_image(path):
    """(pixels as float32 HxWxC, spec), read as stored (no alpha association change)."""
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    inp = oiio.ImageInput.open(path, config)
    assert inp, oiio.geterror()
    spec = inp.spec()
    px = inp.read_image(oiio.FLOAT)
    inp.close()
    return px, spec


def temp_files(folder):
    return [f for f in os.listdir(folder) if ".inkplay-" in f and f.endswith(".tmp")]


@pytest.fixture
def tmp(tmp_path):
    return tmp_path


def render_blender(folder, frames, *args):
    """tests/blender/scene.py rendered headless into `folder` (shot.0001.exr ...): a
    real renderer's frames, never files of ours; Blender is installed by
    scripts/install-deps.sh --test, so a missing one fails the test."""
    assert shutil.which("blender"), "blender is installed by scripts/install-deps.sh --test"
    # (the sanitizer stage preloads its runtimes into the plugins' hosts: not into Blender)
    env = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "ASAN_OPTIONS")}
    p = subprocess.run(["blender", "-b", "-P", os.path.join(SOURCE, "tests/blender/scene.py"), "--", str(folder),
                        "--frames", str(frames), *args], capture_output=True, text=True, timeout=600, env=env)
    last = folder / ("shot.%04d.exr" % frames)
    assert p.returncode == 0 and last.exists(), p.stdout[-2000:] + p.stderr[-2000:]
    return folder
