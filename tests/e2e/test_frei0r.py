"""The frei0r filter (plugins/frei0r) in its real hosts: Debian's ffmpeg and melt (MLT),
with FREI0R_PATH pointing at the build. Ink appears where the clip had alpha and
nowhere else, and a second run gives the same frames."""
import ctypes
import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import SOURCE, read_image, stroke_rgba, write_image

FREI0R_DIR = os.environ.get("INKPLAY_FREI0R_DIR", os.path.join(SOURCE, "build", "frei0r-1"))
W, H, FRAMES = 64, 48, 6
# frei0r parameters are 0..1 (the plugin's explanations give each range): here
# stepsPerFrame 0.05 -> 6 steps, omega 0.66 -> 1.304.
PARAMS = {"stepsPerFrame": 0.05, "omega": 0.66}


def host_env():
    assert os.path.exists(os.path.join(FREI0R_DIR, "inkplay.so")), FREI0R_DIR
    return dict(os.environ, FREI0R_PATH=FREI0R_DIR)


def clip(folder):
    """Six RGBA PNG frames: a stroke on the left moving down, transparent elsewhere."""
    for i in range(FRAMES):
        write_image(str(folder / ("in.%04d.png" % (i + 1))), stroke_rgba(w=W, h=H, cx=16, cy=12 + 4 * i, r=5))
    return str(folder / "in.%04d.png")


def frames(folder, prefix):
    return [read_image(str(folder / ("%s.%04d.png" % (prefix, i + 1))))[0] for i in range(FRAMES)]


def check_ink(out):
    last = out[-1]
    assert last.shape == (H, W, 4)
    assert last[12:32, 10:22, 3].max() > 0.4  # ink on the stroke's path
    assert np.all(last[:, 40:, 3] == 0)  # no alpha in: no ink out
    # ink stays where it bled: the first frame's stroke is still in the last frame
    assert last[12, 16, 3] > 0.15
    assert not np.array_equal(out[0], out[-1])  # it moved on from frame to frame


def run_ffmpeg(folder, prefix, pattern):
    assert shutil.which("ffmpeg"), "ffmpeg is installed by scripts/install-deps.sh"
    # ffmpeg takes the parameters in order: config (left empty), then omega, speedScale,
    # waterAmount, glueAmount, epsilonS, epsilonB, stepsPerFrame.
    params = "|%g|0.4615|0.25|0.3|0.01|0.5|%g" % (PARAMS["omega"], PARAMS["stepsPerFrame"])
    p = subprocess.run(["ffmpeg", "-v", "error", "-nostdin", "-y", "-i", pattern, "-vf",
                        "frei0r=filter_name=inkplay:filter_params=" + params, "-pix_fmt", "rgba",
                        str(folder / (prefix + ".%04d.png"))], env=host_env(), capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    return frames(folder, prefix)


def run_twice(host, tmp):
    """The clip through `host` twice: ink where it belongs, and the same frames both times."""
    pattern = clip(tmp)
    one, two = host(tmp, "a", pattern), host(tmp, "b", pattern)
    check_ink(one)
    for x, y in zip(one, two):
        assert np.array_equal(x, y)
    return one


def test_ffmpeg_runs_the_filter_on_a_clip(tmp):
    one = run_twice(run_ffmpeg, tmp)
    assert np.all(one[-1][:, 40:, :3] == 1)  # bare white paper (MLT zeroes transparent colour)


def melt_to_pngs(args, folder, prefix):
    """Run melt with its avformat consumer writing `prefix`.%04d.png, and read the frames.

    Debian 12's melt (7.12) has a start-up race under load: now and then it exits 0 having
    written no frame, or writes none and never exits. Reproduced with melt's own `composite`
    transition in place of ours (80 runs on two busy cores: one hang, one empty exit), so
    the test retries such a run (a frame missing, or no exit within 60 s; a real run here
    takes ~1 s) up to four times; any other failure fails at once."""
    pattern = str(folder / (prefix + ".%04d.png"))
    args = list(args) + ["-consumer", "avformat:" + pattern, "vcodec=png", "pix_fmt=rgba", "real_time=0",
                         "terminate_on_pause=1"]
    for attempt in range(4):
        try:
            p = subprocess.run(args, env=host_env(), capture_output=True, text=True, timeout=60,
                               stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            continue
        assert p.returncode == 0, p.stderr
        if all(os.path.exists(pattern % (i + 1)) for i in range(FRAMES)):
            return frames(folder, prefix)
    raise AssertionError("melt wrote no complete clip in four attempts: " + " ".join(args))


def run_melt(folder, prefix, pattern, extra=()):
    assert shutil.which("melt"), "melt is installed by scripts/install-deps.sh"
    movie = str(folder / "clip.mov")  # MLT reads stills through Qt, which wants X: a movie with alpha instead
    if not os.path.exists(movie):
        p = subprocess.run(["ffmpeg", "-v", "error", "-nostdin", "-y", "-i", pattern, "-c:v", "qtrle", movie],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
    # MLT names frei0r parameters by their names.
    args = ["melt", "-quiet", movie, "-filter", "frei0r.inkplay"]
    args += ["%s=%g" % kv for kv in PARAMS.items()] + list(extra)
    return melt_to_pngs(args, folder, prefix)


def test_melt_runs_the_filter_on_a_clip(tmp):
    run_twice(run_melt, tmp)


def test_a_config_file_reaches_every_parameter(tmp):
    pattern = clip(tmp)
    plain = run_melt(tmp, "p", pattern)
    cfg = tmp / "ink.cfg"
    cfg.write_text("waterAmount, 6\nepsilonB, 0.002\n")
    wetter = run_melt(tmp, "q", pattern, ["config=" + str(cfg)])
    assert not np.array_equal(plain[-1], wetter[-1])
    assert (wetter[-1][..., 3] > 0).sum() > (plain[-1][..., 3] > 0).sum()  # more water spreads further


class Frei0r:
    """The plugin driven through its C interface, as a host does (ctypes)."""

    class ParamInfo(ctypes.Structure):
        _fields_ = [("name", ctypes.c_char_p), ("type", ctypes.c_int), ("explanation", ctypes.c_char_p)]

    def __init__(self, plugin="inkplay.so"):
        self.lib = ctypes.CDLL(os.path.join(FREI0R_DIR, plugin))
        self.lib.f0r_construct.restype = ctypes.c_void_p
        self.lib.f0r_construct.argtypes = [ctypes.c_uint, ctypes.c_uint]
        self.lib.f0r_update.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_void_p, ctypes.c_void_p]
        self.lib.f0r_set_param_value.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int]
        self.lib.f0r_get_param_info.argtypes = [ctypes.POINTER(self.ParamInfo), ctypes.c_int]
        self.lib.f0r_destruct.argtypes = [ctypes.c_void_p]
        assert self.lib.f0r_init() == 1

    def params(self):
        out = []
        for i in range(14):  # config, the 11 exposed, paper, pigments
            info = self.ParamInfo()
            self.lib.f0r_get_param_info(ctypes.byref(info), i)
            out.append((info.name.decode(), info.type, info.explanation.decode()))
        return out

    def update(self, instance, time, frame, second=None):
        out = np.zeros_like(frame)
        if second is None:
            self.lib.f0r_update(instance, time, frame.ctypes.data, out.ctypes.data)
        else:
            self.lib.f0r_update2.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_void_p, ctypes.c_void_p,
                                             ctypes.c_void_p, ctypes.c_void_p]
            self.lib.f0r_update2(instance, time, frame.ctypes.data, second.ctypes.data, None, out.ctypes.data)
        return out

    def instance(self, config=None):
        instance = self.lib.f0r_construct(W, H)
        if config:
            text = ctypes.c_char_p(str(config).encode())
            self.lib.f0r_set_param_value(instance, ctypes.byref(text), 0)
        return instance


def rgba8(i):
    return (stroke_rgba(w=W, h=H, cx=16, cy=12 + 4 * i, r=5) * 255 + 0.5).astype(np.uint8)


def test_parameters_come_from_the_table_with_their_ranges():
    params = Frei0r().params()
    assert params[0][0] == "config" and params[0][1] == 4  # F0R_PARAM_STRING
    omega = dict((n, e) for n, _, e in params)["omega"]
    assert "relaxation" in omega.lower() and "0.05..1.95" in omega and "default 1.3" in omega
    assert dict((n, t) for n, t, _ in params)["boundaryTrimming"] == 0  # F0R_PARAM_BOOL
    assert params[12][0] == "paper" and params[12][1] == 4 and "hot-press" in params[12][2]  # positions kept
    assert params[13][0] == "pigments" and params[13][1] == 4 and "Kubelka-Munk" in params[13][2]


def test_the_paper_parameter_picks_the_paper():
    host = Frei0r()
    frames = {}
    for paper in (b"xuan", b"hot-press"):
        instance = host.lib.f0r_construct(W, H)
        text = ctypes.c_char_p(paper)
        host.lib.f0r_set_param_value(instance, ctypes.byref(text), 12)
        frames[paper] = [host.update(instance, t / 25, rgba8(t)) for t in range(3)][-1]
        host.lib.f0r_destruct(instance)
    assert not np.array_equal(frames[b"xuan"], frames[b"hot-press"])


def test_the_pigments_parameter_picks_a_palette():
    host = Frei0r()
    frames = {}
    for palette in (b"", b"french-ultramarine", b"burnt-umber"):
        instance = host.lib.f0r_construct(W, H)
        text = ctypes.c_char_p(palette)
        host.lib.f0r_set_param_value(instance, ctypes.byref(text), 13)
        frames[palette] = [host.update(instance, t / 25, rgba8(t)) for t in range(3)][-1].astype(int)
        host.lib.f0r_destruct(instance)
    inked = frames[b""][..., 3] > 128
    blue, umber = frames[b"french-ultramarine"][inked], frames[b"burnt-umber"][inked]
    assert (blue[:, 2] - blue[:, 0]).mean() > 20  # ultramarine: blue over white
    assert (umber[:, 0] - umber[:, 2]).mean() > 20  # umber: red-brown
    assert not np.array_equal(frames[b""], frames[b"french-ultramarine"])


def test_a_seek_backwards_restarts_and_the_same_time_repeats_the_frame():
    host = Frei0r()
    instance = host.lib.f0r_construct(W, H)
    steps = ctypes.c_double(0.05)
    host.lib.f0r_set_param_value(instance, ctypes.byref(steps), 7)  # stepsPerFrame
    first = [host.update(instance, t / 25, rgba8(t)) for t in range(4)]
    assert not np.array_equal(first[0], first[3])
    again = host.update(instance, 3 / 25, rgba8(3))  # asked for the same frame: no steps
    assert np.array_equal(again, first[3])
    after_seek = [host.update(instance, t / 25, rgba8(t)) for t in range(2)]  # time went down: start again
    assert np.array_equal(after_seek[0], first[0]) and np.array_equal(after_seek[1], first[1])
    host.lib.f0r_destruct(instance)


def filter_with_config(tmp, name, text):
    """A filter instance whose config parameter names a file holding `text`."""
    cfg = tmp / name
    cfg.write_text(text)
    host = Frei0r()
    instance = host.lib.f0r_construct(W, H)
    path = ctypes.c_char_p(str(cfg).encode())
    host.lib.f0r_set_param_value(instance, ctypes.byref(path), 0)
    return host, instance


def test_art_direction_is_refused_with_why_and_frames_pass_through(tmp, capfd):
    host, instance = filter_with_config(tmp, "directed.txt", "map waterAmount, ctrl.R, 0.5, 4\n")
    frame = rgba8(0)
    assert np.array_equal(host.update(instance, 0.0, frame), frame)
    host.lib.f0r_destruct(instance)
    assert "a frei0r filter is handed one RGBA frame: it cannot" in capfd.readouterr().err


def test_follow_says_once_that_a_frei0r_host_gives_no_motion_vectors(tmp, capfd):
    host, instance = filter_with_config(tmp, "follow.txt", "temporal, follow\n")
    for i in range(3):
        out = host.update(instance, float(i), rgba8(i))
    host.lib.f0r_destruct(instance)
    assert out[..., 3].max() > 0  # it runs: a write-on
    err = capfd.readouterr().err
    assert err.count("hands over pictures without motion vectors") == 1, err


def band8(w=W, h=H):
    """A band of ink across the whole frame."""
    rgba = np.zeros((h, w, 4), np.uint8)
    rgba[20:28, :, :3], rgba[20:28, :, 3] = (60, 80, 120), 255
    return rgba


def second_input(red):
    """A second input whose R is `red` (per column), the rest 0."""
    frame = np.zeros((H, W, 4), np.uint8)
    frame[..., 0] = np.broadcast_to(np.asarray(red, np.uint8), (H, W))
    return frame


def test_the_map_transition_takes_maps_and_mattes_from_its_second_input(tmp):
    host = Frei0r("inkplay_map.so")
    info = Frei0r.ParamInfo()
    (tmp / "map.txt").write_text("stepsPerFrame, 30\nmap waterAmount, second.R, 0.3, 3\n")
    half = second_input(np.where(np.arange(W) < W // 2, 0, 255))
    instance = host.instance(tmp / "map.txt")
    out = [host.update(instance, t / 25, band8(), half) for t in range(4)][-1]
    host.lib.f0r_destruct(instance)
    inked = (out[..., 3] > 12).sum(axis=0)  # rows the ink reached, per column
    assert inked[W // 2 + 4:-4].mean() > 1.3 * inked[4:W // 2 - 4].mean(), inked
    # A second input at 255 everywhere: hi exactly, the filter's bits at waterAmount 3.
    (tmp / "plain.txt").write_text("stepsPerFrame, 30\nwaterAmount, 3\n")
    filter_host = Frei0r()
    plain = filter_host.instance(tmp / "plain.txt")
    expected = [filter_host.update(plain, t / 25, band8()) for t in range(3)][-1]
    filter_host.lib.f0r_destruct(plain)
    instance = host.instance(tmp / "map.txt")
    mapped = [host.update(instance, t / 25, band8(), second_input(255)) for t in range(3)][-1]
    host.lib.f0r_destruct(instance)
    assert np.array_equal(mapped, expected)
    # A matte from the second input: drier where its R is.
    (tmp / "matte.txt").write_text("stepsPerFrame, 30\nwaterAmount, 3\nmatte waterAmount, second.R, 0.3\n")
    instance = host.instance(tmp / "matte.txt")
    matted = [host.update(instance, t / 25, band8(), half) for t in range(3)][-1]
    host.lib.f0r_destruct(instance)
    inked = (matted[..., 3] > 12).sum(axis=0)
    assert inked[4:W // 2 - 4].mean() > 1.3 * inked[W // 2 + 4:-4].mean(), inked


def test_the_map_transition_refuses_what_a_frame_cannot_carry(tmp, capfd):
    host = Frei0r("inkplay_map.so")
    for line, message in (("object waterAmount, hero*, 3", "object lines need a Cryptomatte"),
                          ("map waterAmount, ctrl.R, 0.5, 4", "'ctrl.R': the inkplay_map transition's channels are")):
        (tmp / "bad.txt").write_text(line + "\n")
        instance = host.instance(tmp / "bad.txt")
        frame = band8()
        assert np.array_equal(host.update(instance, 0.0, frame, second_input(0)), frame)  # passed through
        host.lib.f0r_destruct(instance)
        assert message in capfd.readouterr().err


def test_melt_runs_the_map_transition_with_a_second_track(tmp):
    pattern = clip(tmp)
    movie = str(tmp / "clip.mov")
    p = subprocess.run(["ffmpeg", "-v", "error", "-nostdin", "-y", "-i", pattern, "-c:v", "qtrle", movie],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    results = {}
    for name, colour in (("dry", "0x000000ff"), ("wet", "0xff0000ff")):
        cfg = tmp / "map.txt"
        cfg.write_text("stepsPerFrame, 6\nmap waterAmount, second.R, 0.3, 4\n")
        args = ["melt", "-quiet", movie, "-track", "colour:" + colour, "out=%d" % (FRAMES - 1),
                "-transition", "frei0r.inkplay_map", "a_track=0", "b_track=1", "config=" + str(cfg)]
        results[name] = melt_to_pngs(args, tmp, name)[-1]
    # The second track's red reached the model: more water, the ink spreads further.
    wet, dry = ((results[k][..., 3] > 0.05).sum() for k in ("wet", "dry"))
    assert dry > 20 and wet > 1.2 * dry, (wet, dry)
