#!/usr/bin/env bash
# CI stage: the model's tests (inkplay-sim-unit: the tile scheduler, every phase,
# determinism over thread counts and tilings) under ThreadSanitizer. sim/ runs on
# std::threads here (INKPLAY_STD_THREADS, sim/parallel.h): Debian's libtbb is not
# instrumented, so TSan would flag TBB's own joins. Any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build-tsan/CMakeCache.txt ] || cmake -S . -B build-tsan "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINKPLAY_SANITIZE=thread -DINKPLAY_STD_THREADS=ON
cmake --build build-tsan -j "$(nproc)" --target inkplay-sim-unit
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
build-tsan/tests/inkplay-sim-unit
