"""The run as one process among others: the CPUs it is given (whatever OpenMP's
variables say), and a terminal it shares with a shell: in the background it never
stops for the keyboard, Ctrl-Z gives the terminal back, the bar fits the window."""
import fcntl
import os
import pty
import re
import select
import struct
import subprocess
import sys
import termios
import textwrap
import time

import pytest

from conftest import INKPLAY, stroke_rgba, write_image


def cpu_list(cpus):
    """The kernel's notation: {0, 1, 2, 5} -> "0-2,5"."""
    cpus, ranges = sorted(cpus), []
    for c in cpus:
        if ranges and c == ranges[-1][1] + 1:
            ranges[-1][1] = c
        else:
            ranges.append([c, c])
    return ",".join("%d" % a if a == b else "%d-%d" % (a, b) for a, b in ranges)


def parse_cpu_list(text):
    return {c for r in text.split(",") for c in range(int(r.split("-")[0]), int(r.split("-")[-1]) + 1)}


def thread_cpus(pid):
    """Cpus_allowed_list of every thread of a running process."""
    masks = []
    for tid in os.listdir("/proc/%d/task" % pid):
        try:
            status = open("/proc/%d/task/%s/status" % (pid, tid)).read()
        except (FileNotFoundError, ProcessLookupError):  # a thread that just ended (ENOENT, or ESRCH while it goes)
            continue
        masks.append(re.search(r"Cpus_allowed_list:\s*(\S+)", status).group(1))
    return masks


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="one CPU: nothing to spread over")
@pytest.mark.parametrize("variable", ["OMP_PROC_BIND=close", "GOMP_CPU_AFFINITY=0"])
def test_an_openmp_binding_in_the_environment_leaves_the_run_every_cpu(tmp, variable):
    write_image(str(tmp / "s.tif"), stroke_rgba(w=200, h=150, cx=100, cy=75, r=40))
    ours = os.sched_getaffinity(0)
    name, value = variable.split("=")
    # The slowed writer keeps the run alive with its worker threads made.
    env = dict(os.environ, **{name: value}, INKPLAY_TEST_WRITE_DELAY_MS="2500")
    p = subprocess.Popen([INKPLAY, str(tmp / "s.tif"), "-o", str(tmp / "o.#.exr"), "--set", "simStepExit=2",
                          "--threads", "2", "-v"], env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    # Libraries start threads before main; the look with the most threads (the latest
    # of those) sees them with the run's own: main, TBB's workers, the writer.
    masks, deadline = [], time.time() + 60
    while time.time() < deadline and p.poll() is None:
        try:
            sample = thread_cpus(p.pid)
        except (FileNotFoundError, ProcessLookupError):  # it has just ended
            break
        if len(sample) >= len(masks):
            masks = sample
        time.sleep(0.05)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 0, err
    assert len(masks) >= 4, (masks, err)
    # libgomp bound the process to one CPU before main; every thread works on all again
    assert all(parse_cpu_list(m) >= ours for m in masks), masks
    said = re.search(r"cpus: (\S+) \(taken back from %s, which had bound the process to \d\)" % variable, err)
    assert said and parse_cpu_list(said.group(1)) >= ours, err


# The programs the terminal tests run on a pseudo-terminal: a shell with job control,
# or a small job-control parent (a stopped child must have a parent in its session, or
# the kernel discards the stop, as it does for an orphaned process group).
BACKGROUND_RUN = "set -m; %s & wait $!; echo \"rc=$?\""

STOPPING_PARENT = textwrap.dedent("""
    import os, signal, sys, termios, time
    signal.signal(signal.SIGTTOU, signal.SIG_IGN)  # it takes the terminal back while in the background
    def echo_on():
        return bool(termios.tcgetattr(0)[3] & termios.ECHO)
    go_r, go_w = os.pipe()
    child = os.fork()
    if child == 0:
        os.setpgid(0, 0)
        os.read(go_r, 1)  # until it is the terminal's foreground job
        os.execv(sys.argv[1], sys.argv[1:])
    os.setpgid(child, child)
    os.tcsetpgrp(0, child)
    os.write(go_w, b"x")
    def wait_for(what, seconds):
        deadline = time.time() + seconds
        while time.time() < deadline and not what():
            time.sleep(0.02)
        return what()
    print("keys taken:", wait_for(lambda: not echo_on(), 30), flush=True)
    _, status = os.waitpid(child, os.WUNTRACED)  # the test types Ctrl-Z
    print("stopped:", os.WIFSTOPPED(status), "echo after stop:", echo_on(), flush=True)
    os.tcsetpgrp(0, child)  # fg
    os.kill(child, signal.SIGCONT)
    print("keys taken again:", wait_for(lambda: not echo_on(), 30), flush=True)
    _, status = os.waitpid(child, 0)
    print("rc=%d echo at the end: %s" % (os.waitstatus_to_exitcode(status), echo_on()), flush=True)
""")


def in_terminal(argv, columns=80, on_output=None, timeout=120):
    """Runs argv as the session leader of a new pseudo-terminal of `columns` columns;
    returns everything written to the terminal. on_output(text so far, master fd) may
    type into it."""
    pid, master = pty.fork()
    if pid == 0:
        os.execvp(argv[0], argv)
    fcntl.ioctl(master, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    text, deadline = b"", time.time() + timeout
    while time.time() < deadline:
        ready, _, _ = select.select([master], [], [], 0.1)
        if ready:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # EIO: the last process on the terminal has gone
                break
            if not chunk:
                break
            text += chunk
        if on_output:
            on_output(text.decode(errors="replace"), master)
    else:
        os.kill(pid, 9)
    os.waitpid(pid, 0)
    return text.decode(errors="replace")


def long_run(tmp, steps):
    write_image(str(tmp / "s.tif"), stroke_rgba())
    return [INKPLAY, str(tmp / "s.tif"), "-o", str(tmp / "o.#.exr"), "--set", "simStepExit=1", "--set",
            "stepsPerFrame=%d" % steps]


def test_a_background_run_in_a_terminal_runs_to_the_end(tmp):
    # Taking the keys from the background (tcsetattr) would stop it on SIGTTOU for good.
    command = " ".join(long_run(tmp, 400))
    text = in_terminal(["bash", "--norc", "--noprofile", "-i", "-c", BACKGROUND_RUN % command], timeout=60)
    assert "rc=0" in text, text
    assert (tmp / "o.0001.exr").exists()


def test_ctrl_z_gives_the_shell_its_terminal_back_and_fg_takes_the_keys_again(tmp):
    typed = []

    def type_ctrl_z_once_the_keys_are_taken(text, master):
        if "keys taken: True" in text and not typed:
            os.write(master, b"\x1a")
            typed.append(True)

    text = in_terminal([sys.executable, "-c", STOPPING_PARENT, *long_run(tmp, 25000)],
                       on_output=type_ctrl_z_once_the_keys_are_taken)
    assert "keys taken: True" in text, text
    assert "stopped: True echo after stop: True" in text, text
    assert "keys taken again: True" in text, text
    assert "rc=0 echo at the end: True" in text, text


def test_the_progress_bar_fits_a_narrow_terminal(tmp):
    for n in range(1, 4):
        write_image(str(tmp / ("a_long_shot_name_for_a_narrow_window.%04d.tif" % n)), stroke_rgba())
    text = in_terminal([INKPLAY, str(tmp / "a_long_shot_name_for_a_narrow_window.#.tif"), "-o",
                        str(tmp / "a_long_output_name_for_a_narrow_window.#.exr")], columns=50, timeout=60)
    bars = [re.sub(r"\x1b\[K", "", b) for line in text.split("\n") for b in line.split("\r") if b.startswith("[")]
    assert len(bars) == 3 and "100% 3/3" in bars[-1], text
    assert all(len(b.rstrip()) <= 50 for b in bars), bars
