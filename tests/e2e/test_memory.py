"""The memory the run says it needs, against the peak it really reaches (the
estimate at start, from the real layout). Not run under ASan: its shadow memory
is not the program's."""
import re
import subprocess
import sys

from conftest import INKPLAY, stroke_rgba, write_image


def test_the_printed_memory_estimate_is_close_to_the_measured_peak(tmp):
    write_image(str(tmp / "big.tif"), stroke_rgba(w=720, h=576, cx=300, cy=280, r=60))
    # A fresh interpreter whose only child is inkplay, so its peak is inkplay's alone.
    probe = ("import resource, subprocess, sys; p = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
             "print(p.returncode); print(p.stderr); print('PEAK', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    out = subprocess.run([sys.executable, "-c", probe, INKPLAY, str(tmp / "big.tif"), "-o", str(tmp / "o.#.exr"),
                          "--set", "simStepExit=6", "--aov", "water,fixture"],
                         capture_output=True, text=True, check=True).stdout
    assert out.startswith("0\n"), out
    estimate_mb = float(re.search(r"memory about (\d+) MB", out).group(1))
    peak_mb = int(re.search(r"PEAK (\d+)", out).group(1)) / 1024
    assert abs(estimate_mb - peak_mb) < 0.15 * peak_mb, (estimate_mb, peak_mb)
