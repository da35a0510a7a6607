"""farm/inkplay-farm on a real Slurm cluster (slurm_cluster.py): a chunked shot equals
one uninterrupted run bit for bit, a wedge runs as an array job, and scancel leaves a
valid checkpoint and no partial frame."""
import os
import subprocess
import time

import numpy as np
import pytest

from conftest import INKPLAY, SOURCE, read_image, run, stroke_rgba, temp_files, write_image
from slurm_cluster import SlurmCluster

FARM = os.path.join(SOURCE, "farm", "inkplay-farm")
COMMON = ["--set", "stepsPerFrame=3", "--set", "outputDataType=float", "-q"]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = SlurmCluster(tmp_path_factory.mktemp("slurm"))
    try:
        yield c.start()
    finally:
        c.stop()


def shot(folder, n, w=64, h=48, r=6):
    for i in range(1, n + 1):
        write_image(str(folder / ("s.%04d.tif" % i)), stroke_rgba(w=w, h=h, cx=w // 6 + (w // 12) * i, cy=h // 2, r=r))
    return str(folder / "s.#.tif")


def frames(pattern, numbers):
    return [read_image(pattern.replace("#", "%04d" % n))[0] for n in numbers]


def submit(cluster, folder, *args):
    p = subprocess.run(["/usr/bin/python3", FARM, "submit", "--inkplay", INKPLAY, "--cpus", "1", *map(str, args)],
                       env=cluster.env, cwd=str(folder), capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    ids = p.stdout.split()
    assert ids and all(i.isdigit() for i in ids), p.stdout
    return ids, p.stderr


def log_text(folder):
    return "".join(open(os.path.join(folder, f)).read() for f in sorted(os.listdir(folder)) if f.endswith(".log"))


def test_a_shot_in_three_chunks_equals_one_uninterrupted_run(cluster, tmp):
    source = shot(tmp, 9)
    assert run(source, "-o", tmp / "one.#.exr", *COMMON)[0] == 0
    (tmp / "ink").mkdir()
    ids, what = submit(cluster, tmp, "--frames", "1-9", "--chunk", "3", "--checkpoint-every", "4", "--",
                       source, "-o", "ink/c.#.exr", *COMMON)
    assert len(ids) == 3, what
    states = cluster.wait_until_done(ids)
    logs = log_text(tmp / "ink" / "logs")
    assert states == ["COMPLETED"] * 3, logs
    # each chunk after the first waited for the one before, and resumed from its checkpoint
    jobs = [cluster.job(i)[0] for i in ids]
    for before, after in zip(jobs, jobs[1:]):
        assert after["StartTime"] >= before["EndTime"]
    for k, chunk in enumerate([(1, 2, 3), (4, 5, 6), (7, 8, 9)]):  # each chunk ran its frames only
        log = open(tmp / "ink" / "logs" / ("c.c%d-%s.log" % (k + 1, ids[k]))).read()
        assert [n for n in range(1, 10) if "inkplay: frame %d ok" % n in log] == list(chunk), log
    for a, b in zip(frames(str(tmp / "one.#.exr"), range(1, 10)), frames(str(tmp / "ink" / "c.#.exr"), range(1, 10))):
        assert np.array_equal(a, b)


def test_a_three_way_wedge_runs_as_array_jobs_chained_task_by_task(cluster, tmp):
    source = shot(tmp, 4)
    wedges = {"omega0.9": ["omega=0.9"], "omega1.3": ["omega=1.3"], "omega1.6_waterAmount3": ["omega=1.6",
                                                                                                 "waterAmount=3"]}
    ids, what = submit(cluster, tmp, "--frames", "1-4", "--chunk", "2", "--wedge", "omega=0.9", "--wedge",
                       "omega=1.3", "--wedge", "omega=1.6 waterAmount=3", "--",
                       source, "-o", "w/{wedge}/s.#.exr", *COMMON)
    assert len(ids) == 2, what
    for name in wedges:
        assert name in what
    states = cluster.wait_until_done(ids)
    assert states == ["COMPLETED"] * 6, log_text(tmp / "w" / "logs")
    tasks = [cluster.job(j) for j in ids]
    for chunk, job_id in zip(tasks, ids):  # one array job per chunk, one task per wedge
        assert sorted(t["ArrayTaskId"] for t in chunk) == ["0", "1", "2"]
        assert {t["ArrayJobId"] for t in chunk} == {job_id}
    for k in range(3):  # task k of chunk 2 started once task k of chunk 1 had ended
        first = next(t for t in tasks[0] if t["ArrayTaskId"] == str(k))
        second = next(t for t in tasks[1] if t["ArrayTaskId"] == str(k))
        assert second["StartTime"] >= first["EndTime"]
    results = {}
    for name, settings in wedges.items():
        results[name] = frames(str(tmp / "w" / name / "s.#.exr"), range(1, 5))
    assert not np.array_equal(results["omega0.9"][3], results["omega1.3"][3])
    assert not np.array_equal(results["omega1.3"][3], results["omega1.6_waterAmount3"][3])
    # a wedge is exactly the shot run by hand with its settings
    sets = [a for s in wedges["omega1.6_waterAmount3"] for a in ("--set", s)]
    assert run(source, "-o", tmp / "by_hand.#.exr", *COMMON, *sets)[0] == 0
    for a, b in zip(frames(str(tmp / "by_hand.#.exr"), range(1, 5)), results["omega1.6_waterAmount3"]):
        assert np.array_equal(a, b)


def test_scancel_leaves_a_valid_checkpoint_and_no_partial_frame(cluster, tmp):
    source = shot(tmp, 6, w=96, h=64, r=9)
    slow = ["--set", "stepsPerFrame=3000", "--set", "outputDataType=float", "-q"]
    (tmp / "ink").mkdir()
    ids, _ = submit(cluster, tmp, "--frames", "1-6", "--checkpoint-every", "50", "--", source, "-o", "ink/k.#.exr",
                    *slow)
    cluster.wait_until_running(ids[0])
    deadline = time.time() + 120
    while not os.path.exists(tmp / "ink" / "k.0001.exr") and time.time() < deadline:
        time.sleep(0.2)
    cluster.command("scancel", ids[0])
    states = cluster.wait_until_done(ids)
    logs = log_text(tmp / "ink" / "logs")
    assert states == ["CANCELLED"], logs
    assert "interrupted by SIGTERM" in logs
    written = sorted(f for f in os.listdir(tmp / "ink") if f.startswith("k.0"))
    assert 1 <= len(written) < 6, written  # stopped in the middle of the shot
    assert temp_files(tmp / "ink") == []
    for f in written:
        read_image(str(tmp / "ink" / f))  # complete: every pixel reads
    # the checkpoint is valid (its hash is checked on load) and continues the run exactly
    rc, _, err = run(source, "-o", tmp / "ink" / "k.#.exr", "--resume", *slow)
    assert rc == 0, err
    assert run(source, "-o", tmp / "one.#.exr", *slow)[0] == 0
    for a, b in zip(frames(str(tmp / "one.#.exr"), range(1, 7)), frames(str(tmp / "ink" / "k.#.exr"), range(1, 7))):
        assert np.array_equal(a, b)
