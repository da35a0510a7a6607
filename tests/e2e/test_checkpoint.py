"""Checkpoints and resume: chunks and interrupted runs give the bits of one
uninterrupted run; checkpoints of other parameters or input are refused."""
import os
import signal
import subprocess
import time

import numpy as np
import OpenImageIO as oiio

from conftest import INKPLAY, read_image, run, stroke_rgba, temp_files, write_image

COMMON = ["--set", "stepsPerFrame=3", "--set", "outputDataType=float", "-q"]


def shot(folder, n=6):
    for i in range(1, n + 1):
        write_image(str(folder / ("s.%04d.tif" % i)), stroke_rgba(w=64, h=48, cx=12 + 6 * i, cy=24, r=6))


def frames(folder, prefix, numbers):
    return [read_image(str(folder / ("%s.%04d.exr" % (prefix, n))))[0] for n in numbers]


def test_chunks_continue_each_other_bit_for_bit(tmp):
    shot(tmp)
    assert run(tmp / "s.#.tif", "-o", tmp / "one.#.exr", *COMMON)[0] == 0
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "4", *COMMON)
    assert rc == 0, err
    for chunk in ("3-4", "5-6"):
        rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", chunk, "--resume",
                         "--checkpoint-every", "4", *COMMON)
        assert rc == 0, err
    for a, b in zip(frames(tmp, "one", range(1, 7)), frames(tmp, "c", range(1, 7))):
        assert np.array_equal(a, b)


def test_the_checkpoint_holds_every_plane_losslessly_with_its_hash(tmp):
    shot(tmp, 2)
    assert run(tmp / "s.#.tif", "-o", tmp / "o.#.exr", "--checkpoint-every", "2", *COMMON)[0] == 0
    inp = oiio.ImageInput.open(str(tmp / "o.checkpoint.exr"))
    spec = inp.spec()
    names = set(spec.channelnames)
    for name in ["s", "rho", "ux", "uy", "rho_prev", "rho_trim", "evaporated", "h", "grain", "alum", "pinning",
                 "relief", "kappa", "pinned", "deposited", "dried"] + ["f.%d" % i for i in range(9)] + [
                     "%s.%d" % (l, c) for l in ("ps", "pf", "px") for c in range(4)] + [
                     "under.%d" % c for c in range(3)]:
        assert name in names, name
    # The default palette's three dyes and glue; no alpha pigment (a palette that accumulates)
    assert "ps.4" not in names and spec.get_string_attribute("inkplay:alpha_pigment") == "0"
    assert spec.format == "float" and spec.get_string_attribute("compression") == "zip"
    assert spec.get_string_attribute("inkplay:step") == "6"
    assert spec.get_string_attribute("inkplay:state_hash").startswith("xxh64:")
    assert len(spec.get_string_attribute("inkplay:state_hash")) == 6 + 16
    assert os.path.exists(tmp / "o.checkpoint.previous.exr")  # the one before is kept


def test_an_interrupted_run_resumed_gives_the_uninterrupted_frames(tmp):
    write_image(str(tmp / "big.tif"), stroke_rgba(w=320, h=240, cx=150, cy=120, r=40))
    args = [str(tmp / "big.tif"), "--set", "simStepExit=60", "--set", "outputDataType=float", "-q"]
    assert run(*args, "-o", tmp / "one.#.exr")[0] == 0
    p = subprocess.Popen([INKPLAY, *args, "-o", str(tmp / "r.#.exr"), "--checkpoint-every", "1000"],
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.exists(tmp / "r.0010.exr"):
        time.sleep(0.02)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 143, err
    assert os.path.exists(tmp / "r.checkpoint.exr")  # written at the step boundary it stopped at
    assert not os.path.exists(tmp / "r.0060.exr")
    assert temp_files(tmp) == []
    rc, _, err = run(*args, "-o", tmp / "r.#.exr", "--resume")
    assert rc == 0, err
    for a, b in zip(frames(tmp, "one", range(1, 61)), frames(tmp, "r", range(1, 61))):
        assert np.array_equal(a, b)


def test_a_checkpoint_of_other_parameters_or_input_is_refused(tmp):
    shot(tmp, 3)
    assert run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "3", *COMMON)[0] == 0
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "3", "--resume", "--set", "omega=0.9",
                     *COMMON)
    assert rc == 78 and "was made with other parameters (omega=1.3, now omega=0.9)" in err
    os.rename(tmp / "s.0001.tif", tmp / "s.0002.tif.bak")
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "3", "--resume", *COMMON)
    assert rc == 78 and "was made from another input" in err


def test_a_damaged_checkpoint_falls_back_to_the_previous_one(tmp):
    shot(tmp, 3)
    assert run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "3", *COMMON)[0] == 0
    data = bytearray(open(tmp / "c.checkpoint.exr", "rb").read())
    data[len(data) // 2] ^= 0xFF
    open(tmp / "c.checkpoint.exr", "wb").write(bytes(data))
    # the previous one (step 3, frame 2 after one step) is older than the end of the chunk:
    rc, out, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "2-3", "--resume", "--set",
                       "stepsPerFrame=3", "--set", "outputDataType=float")
    assert rc == 0, err
    assert "resuming from %s" % (tmp / "c.checkpoint.previous.exr") in err
    os.remove(tmp / "c.checkpoint.previous.exr")
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "3", "--resume", *COMMON)
    assert rc == 66 and "no valid checkpoint" in err and "damaged" in err


def test_a_checkpoint_with_unreadable_metadata_falls_back_to_the_previous_one(tmp):
    shot(tmp, 3)
    assert run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "1-2", "--checkpoint-every", "3", *COMMON)[0] == 0
    # A number that is not one (a hand edit, a foreign tool): rejected, not a crash.
    subprocess.run(["oiiotool", str(tmp / "c.checkpoint.exr"), "--attrib", "inkplay:next_frame", "3x",
                    "-d", "float", "-o", str(tmp / "c.checkpoint.exr")], check=True)
    rc, out, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "2-3", "--resume", "--set",
                       "stepsPerFrame=3", "--set", "outputDataType=float")
    assert rc == 0, err
    assert "resuming from %s" % (tmp / "c.checkpoint.previous.exr") in err


def test_a_run_killed_right_after_a_checkpoint_resumes_with_every_frame(tmp):
    # The writer slowed (a test hook) so that frames queue behind the simulation; a
    # checkpoint is only written once the frames before it are on the disk, so SIGKILL
    # right after one loses nothing.
    write_image(str(tmp / "s.tif"), stroke_rgba())
    args = [str(tmp / "s.tif"), "--set", "simStepExit=24", "--set", "outputDataType=float", "-q"]
    assert run(*args, "-o", tmp / "one.#.exr")[0] == 0
    env = dict(os.environ, INKPLAY_TEST_WRITE_DELAY_MS="150")
    p = subprocess.Popen([INKPLAY, *args, "-o", str(tmp / "r.#.exr"), "--checkpoint-every", "6"], env=env,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.exists(tmp / "r.checkpoint.exr"):
        time.sleep(0.005)
    p.kill()
    p.communicate(timeout=60)
    assert p.returncode == -signal.SIGKILL
    assert not os.path.exists(tmp / "r.0024.exr")  # killed mid-shot
    rc, _, err = run(*args, "-o", tmp / "r.#.exr", "--resume", "--checkpoint-every", "6")
    assert rc == 0, err
    for a, b in zip(frames(tmp, "one", range(1, 25)), frames(tmp, "r", range(1, 25))):
        assert np.array_equal(a, b)


def test_resume_refuses_when_frames_before_the_checkpoint_are_gone(tmp):
    shot(tmp, 4)
    assert run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "1-3", "--checkpoint-every", "2", *COMMON)[0] == 0
    os.remove(tmp / "c.0003.exr")
    rc, _, err = run(tmp / "s.#.tif", "-o", tmp / "c.#.exr", "--frames", "4", "--resume", *COMMON)
    assert rc == 66 and "c.0003.exr, written before it, is missing" in err, err
