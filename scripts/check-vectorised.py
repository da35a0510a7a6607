#!/usr/bin/env python3
"""Every loop the simulation marks `#pragma GCC ivdep` is vectorised by the compiler,
in each of the versions a farm machine runs.

The fast path's speed rests on its row loops being vectorised, and GCC says nothing
when one is not: a branch, a helper it stopped inlining or a loop condition of the
wrong shape leaves the loop scalar, with the same bits, several times slower. A kernel
is compiled three times (INKPLAY_VECTOR_CLONES: AVX-512, AVX2 and the SSE2 default), and
GCC may vectorise a loop in one version and not in another (the sampler of temporal
follow was vectorised for SSE2 only, and ran scalar on every AVX2 machine). This
compiles each source file under src/sim/ again with the build's own command
(compile_commands.json), once per version (-march=x86-64-v4, -v3, x86-64, without the
clones) with -fopt-info-vec-all, and fails naming each marked loop GCC did not
vectorise for AVX2 or AVX-512, with GCC's reason. Loops left scalar in the SSE2
version only (machines without AVX2) are listed, not failed.

usage: check-vectorised.py BUILD_DIR
"""

import concurrent.futures
import json
import os
import re
import subprocess
import sys

PRAGMA = "#pragma GCC ivdep"
VERSIONS = [("x86-64-v4", True), ("x86-64-v3", True), ("x86-64", False)]  # (-march, must vectorise)


def marked_loops(path):
    """1-based line numbers of the loops after each ivdep pragma."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    return [i + 2 for i, line in enumerate(lines) if line.strip() == PRAGMA], lines


def report_for(entry, march):
    args = entry["command"].split()
    args[args.index("-o") + 1] = os.devnull
    flags = ["-DINKPLAY_NO_CLONES", f"-march={march}", "-fopt-info-vec-all"]
    done = subprocess.run(args + flags, cwd=entry["directory"], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"check-vectorised: {entry['file']} did not compile:\n{done.stderr}")
    return done.stderr


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().split("\n")[-1])
    build = sys.argv[1]
    with open(os.path.join(build, "compile_commands.json"), encoding="utf-8") as f:
        entries = json.load(f)
    source = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src", "sim") + os.sep
    checked, scalar, noted = 0, [], []
    jobs = []
    for entry in entries:
        path = os.path.abspath(os.path.join(entry["directory"], entry["file"]))
        if path.startswith(source) and marked_loops(path)[0]:
            jobs += [(entry, path, march, required) for march, required in VERSIONS]
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        reports = list(pool.map(lambda job: report_for(job[0], job[2]), jobs))
    for (entry, path, march, required), report in zip(jobs, reports):
        loops, lines = marked_loops(path)
        if march == VERSIONS[0][0]:
            checked += len(loops)
        rel = "src/" + os.path.relpath(path, os.path.dirname(source[:-1]))
        at = re.escape(path)
        for n in loops:
            # A loop inlined in several places is reported once per place: it is
            # vectorised where no place reports it left scalar.
            done = re.search(at + rf":{n}:\d+: optimized: loop vectorized", report)
            failed = re.search(at + rf":{n}:\d+: missed: couldn't vectorize loop", report)
            if done and not failed:
                continue
            reasons = sorted(set(re.findall(at + rf":{n}:\d+: missed: (not vectorized: .*)", report)))
            line = f"{rel}:{n} ({march}): {lines[n - 1].strip()}  ({'; '.join(reasons) or 'no reason given'})"
            (scalar if required else noted).append(line)
    if checked == 0:
        sys.exit("check-vectorised: no marked loop found: is BUILD_DIR the build of this source tree?")
    for line in noted:
        print(f"note: scalar in the SSE2 version only: {line}")
    for line in scalar:
        print(f"not vectorised: {line}")
    failed_loops = len({line.split(" (")[0] for line in scalar})
    print(f"check-vectorised: {checked - failed_loops} of {checked} marked loops vectorised for AVX2 and AVX-512"
          f" ({len(noted)} scalar in the SSE2 version)")
    sys.exit(1 if scalar else 0)


if __name__ == "__main__":
    main()
