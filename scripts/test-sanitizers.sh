#!/usr/bin/env bash
# CI stage: the whole test suite again, built with AddressSanitizer and
# UndefinedBehaviorSanitizer (any report fails the run). Needs install-deps.sh first.
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build-asan/CMakeCache.txt ] || cmake -S . -B build-asan "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINKPLAY_SANITIZE=address,undefined
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd build-asan
# Left out: the benchmark smoke test (times nothing useful here), the memory estimate
# test (ASan's shadow memory is not the program's), and the look tests of drops and
# papers (each runs drops for 2000 steps: ten minutes under ASan; the strokes' look
# test stays, with the model's own tests every phase and kernel are checked here); for the
# same reason the pigment effects (test_pigments, test_watercolour_effects: washes dried
# for 3000-5000 steps, over ten minutes under ASan; the pigments' code is checked here by
# the model's tests, pigment_optics_test and the fast path's palette and glazing scenes,
# and by the Python and frei0r palette tests among the plugins').
plugins='^e2e\.test_(frei0r|python_module|install)$'  # (install runs the installed module too)
slow='^look\.test_(drop|papers)$|^e2e\.test_(pigments|watercolour_effects)$'
ctest --output-on-failure -j "$(nproc)" -E "^bench\.|^e2e\.test_memory\$|$slow|$plugins"
# The plugins load into hosts built without ASan (python3, ffmpeg, melt; the install
# test imports the installed module): the
# sanitizer runtimes must come first in those processes. Their own leaks are not ours.
LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)" \
  ASAN_OPTIONS=abort_on_error=1:detect_leaks=0 ctest --output-on-failure -j "$(nproc)" -R "$plugins"
