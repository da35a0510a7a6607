#!/usr/bin/env python3
"""Every loop the simulation marks `#pragma GCC ivdep` is vectorised by the compiler.

The fast path's speed rests on its row loops being vectorised, and GCC says nothing
when one is not: a branch, a helper it stopped inlining or a loop condition of the
wrong shape leaves the loop scalar, with the same bits, several times slower. This
compiles each source file under src/sim/ again with the build's own command
(compile_commands.json) and -fopt-info-vec, and fails naming each marked loop GCC did
not vectorise, with GCC's reason.

usage: check-vectorised.py BUILD_DIR
"""

import json
import os
import re
import subprocess
import sys

PRAGMA = "#pragma GCC ivdep"


def marked_loops(path):
    """1-based line numbers of the loops after each ivdep pragma."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    return [i + 2 for i, line in enumerate(lines) if line.strip() == PRAGMA], lines


def compile_with(entry, flag):
    args = entry["command"].split()
    args[args.index("-o") + 1] = os.devnull
    done = subprocess.run(args + [flag], cwd=entry["directory"], capture_output=True, text=True)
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
    checked, scalar = 0, []
    for entry in entries:
        path = os.path.abspath(os.path.join(entry["directory"], entry["file"]))
        if not path.startswith(source):
            continue
        loops, lines = marked_loops(path)
        if not loops:
            continue
        report = compile_with(entry, "-fopt-info-vec-optimized")
        done = re.finditer(re.escape(path) + r":(\d+):\d+: optimized: loop vectorized", report)
        vectorised = {int(m.group(1)) for m in done}
        checked += len(loops)
        missing = [n for n in loops if n not in vectorised]
        if missing:
            why = compile_with(entry, "-fopt-info-vec-missed")
            for n in missing:
                reasons = sorted(set(re.findall(re.escape(path) + rf":{n}:\d+: missed: (not vectorized: .*)", why)))
                rel = os.path.relpath(path, os.path.dirname(source[:-1]))
                scalar.append(f"src/{rel}:{n}: {lines[n - 1].strip()}  ({'; '.join(reasons) or 'no reason given'})")
    if checked == 0:
        sys.exit("check-vectorised: no marked loop found: is BUILD_DIR the build of this source tree?")
    for line in scalar:
        print(f"not vectorised: {line}")
    print(f"check-vectorised: {checked - len(scalar)} of {checked} marked loops vectorised")
    sys.exit(1 if scalar else 0)


if __name__ == "__main__":
    main()
