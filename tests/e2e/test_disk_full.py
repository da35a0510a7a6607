"""Disk full while writing: the run stops with the cannot-write code, the temp file
is gone and the frames written before are intact. Uses a small tmpfs (root, as CI)."""
import os
import shutil
import subprocess

import numpy as np
import OpenImageIO as oiio

from conftest import read_image, run, stroke_rgba, temp_files, write_image


def test_disk_full_stops_cleanly_and_keeps_earlier_frames(tmp):
    write_image(str(tmp / "s.tif"), stroke_rgba(w=64, h=48, cx=30, cy=22, r=10))
    full = tmp / "full"
    full.mkdir()
    # one 64x48 float RGBA EXR without compression is about 50 kB: two fit, not three
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=120k", "tmpfs", str(full)],
                             capture_output=True, text=True)
    assert mounted.returncode == 0, "cannot mount a tmpfs for the test: " + mounted.stderr
    try:
        rc, _, err = run(tmp / "s.tif", "-o", full / "o.#.exr", "--set", "simStepExit=5", "--set",
                         "compression=none", "--set", "outputDataType=float",
                         "--set", "alumTexture=" + str(tmp / "alum.tif"),
                         "--set", "pinningTexture=" + str(tmp / "pin.tif"))
        assert rc == 73, err
        assert "o.0003.exr: cannot write: no space left on device" in err, err
        assert sorted(os.listdir(full)) == ["o.0001.exr", "o.0002.exr"]
        assert temp_files(full) == []
        for name in ("o.0001.exr", "o.0002.exr"):
            px, _ = read_image(str(full / name))
            assert px[22, 30, 3] > 0.5
    finally:
        subprocess.run(["umount", str(full)], check=True)


def test_a_read_only_folder_is_named_as_such(tmp):
    write_image(str(tmp / "s.tif"), stroke_rgba(w=64, h=48, cx=30, cy=22, r=10))
    ro = tmp / "ro"
    ro.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(ro)],
                             capture_output=True, text=True)
    assert mounted.returncode == 0, "cannot mount a tmpfs for the test: " + mounted.stderr
    try:
        rc, _, err = run(tmp / "s.tif", "-o", ro / "o.#.exr", "--set", "simStepExit=2")
        assert rc == 73, err
        # (the lock beside the output is the first thing written there)
        assert "ro/o.lock: cannot take the output lock: read-only file system" in err, err
    finally:
        subprocess.run(["umount", str(ro)], check=True)


def decode_failure(path):
    """None when every pixel of the file decodes, else the reader's message."""
    inp = oiio.ImageInput.open(path)
    if not inp:
        return oiio.geterror() or "does not open"
    pixels = inp.read_image("float")
    why = inp.geterror()
    inp.close()
    return None if pixels is not None and not why else (why or "pixels do not decode")


def moving_shot(folder, n=6):
    for i in range(1, n + 1):
        write_image(str(folder / ("s.%04d.tif" % i)), stroke_rgba(w=96, h=64, cx=20 + 8 * i, cy=32, r=8))


def test_every_file_under_a_final_name_decodes_and_resume_finishes_the_shot(tmp):
    """A full disk at every point of a shot's frames and checkpoints (tmpfs mounts of
    sizes tens of kB apart, so each run is cut in another frame or checkpoint, at another
    byte of it): every file standing under a final name decodes to its last pixel,
    and the shot finished on a larger disk (--resume from the checkpoint that
    survived, or from the start keeping the frames) has the uninterrupted run's bits."""
    moving_shot(tmp)
    paper = ["--set", "alumTexture=" + str(tmp / "alum.tif"), "--set", "pinningTexture=" + str(tmp / "pin.tif")]
    # (frames about as large as a checkpoint, so that the cuts fall in both)
    common = ["--set", "stepsPerFrame=3", "--checkpoint-every", "6", "--set", "compression=none",
              "--set", "outputDataType=float", "-q", *paper]
    for ext in ("exr", "tif"):
        rc, _, err = run(tmp / "s.#.tif", "-o", tmp / ("one.#." + ext), *common)
        assert rc == 0, err
    cut_in = {"frame": 0, "checkpoint": 0}
    for ext, sizes in (("exr", range(8, 1100, 36)), ("tif", range(8, 1000, 52))):
        whole = [read_image(str(tmp / ("one.%04d.%s" % (n, ext))))[0] for n in range(1, 7)]
        for kb in sizes:
            full = tmp / ("full%s%d" % (ext, kb))
            full.mkdir()
            mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%dk" % kb, "tmpfs", str(full)],
                                     capture_output=True, text=True)
            assert mounted.returncode == 0, "cannot mount a tmpfs for the test: " + mounted.stderr
            try:
                rc, _, err = run(tmp / "s.#.tif", "-o", full / ("o.#." + ext), *common)
                assert rc in (0, 73), err
                if rc == 73:
                    assert "no space left on device" in err, err
                    cut_in["checkpoint" if "checkpoint" in err else "frame"] += 1
                assert temp_files(full) == []
                kept = sorted(os.listdir(full))
                for name in kept:
                    if name.endswith("." + ext) or name.endswith(".exr"):
                        assert decode_failure(str(full / name)) is None, (kb, name, decode_failure(str(full / name)))
                rest = tmp / ("rest%s%d" % (ext, kb))
                shutil.copytree(full, rest)
            finally:
                subprocess.run(["umount", str(full)], check=True)
            resumable = os.path.exists(rest / "o.checkpoint.exr")
            rc, _, err = run(tmp / "s.#.tif", "-o", rest / ("o.#." + ext), *common,
                             "--resume" if resumable else "--skip-existing")
            assert rc == 0, (kb, err)
            for n in range(1, 7):
                px, _ = read_image(str(rest / ("o.%04d.%s" % (n, ext))))
                assert np.array_equal(px, whole[n - 1]), (ext, kb, n)
    # the sizes cut the shot both while a frame and while a checkpoint was written
    assert cut_in["frame"] >= 5 and cut_in["checkpoint"] >= 5, cut_in


def test_skip_existing_writes_again_a_frame_that_does_not_decode(tmp):
    moving_shot(tmp, 3)
    common = ["--set", "stepsPerFrame=3", "-q"]
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "o.#.exr", *common)
    assert rc == 0, err
    whole, _ = read_image(str(tmp / "o.0002.exr"))
    data = (tmp / "o.0002.exr").read_bytes()
    (tmp / "o.0002.exr").write_bytes(data[: len(data) - 300])  # its last chunk and more cut off
    assert decode_failure(str(tmp / "o.0002.exr")) is not None
    rc, out, err = run(tmp / "s.#.tif", "-o", tmp / "o.#.exr", "--skip-existing", *common[:-1])
    assert rc == 0, err
    assert "o.0002.exr: exists but does not decode" in err and "written again" in err, err
    assert "o.0001.exr (exists, kept)" in out + err and "o.0003.exr (exists, kept)" in out + err
    px, _ = read_image(str(tmp / "o.0002.exr"))
    assert np.array_equal(px, whole)


def test_resume_refuses_a_frame_before_its_checkpoint_that_does_not_decode(tmp):
    moving_shot(tmp, 4)
    common = ["--set", "stepsPerFrame=3", "-q"]
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "o.#.exr", "--frames", "1-2", "--checkpoint-every", "3", *common)
    assert rc == 0, err
    data = (tmp / "o.0002.exr").read_bytes()  # the last frame written before the checkpoint
    (tmp / "o.0002.exr").write_bytes(data[: len(data) // 2])
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "o.#.exr", "--frames", "3-4", "--resume", *common)
    assert rc != 0
    assert "o.0002.exr, written before it, is missing or does not decode" in err, err
