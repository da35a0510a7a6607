#!/usr/bin/env bash
# CI stage: the same frames on every machine. The default build carries AVX-512, AVX2
# and baseline versions of the kernels (sim/vector_clones.h) and runs the best one
# the CPU has; this builds for AVX2 alone (x86-64-v3), runs the model's tests and the
# half conversions there, then renders the demo with both builds and requires every
# frame and AOV to be bit-identical. (The baseline versions run in the sanitizer
# stages.) Needs build/ (scripts/build.sh) and a CPU with AVX2.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! grep -qw avx2 /proc/cpuinfo; then
  echo "test-isa: this CPU has no AVX2; nothing to compare" >&2
  exit 1
fi
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build/CMakeCache.txt ] || bash scripts/build.sh
[ -f build-avx2/CMakeCache.txt ] || cmake -S . -B build-avx2 "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DINKPLAY_ISA=x86-64-v3
cmake --build build-avx2 -j "$(nproc)" --target inkplay inkplay-sim-unit inkplay-unit
build-avx2/tests/inkplay-sim-unit
build-avx2/tests/inkplay-unit -tc='*half*'

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for b in build build-avx2; do
  mkdir -p "$out/$b"
  "$b/inkplay" sequences/demo/config.txt -o "$out/$b/ink.#.exr" -q --threads 2 \
    --set outputDataType=float --aov water,velocity,flow,fixture
done
frames=0
for f in "$out"/build/ink.*.exr; do
  name=$(basename "$f")
  a=$(oiiotool --hash "$f" | grep SHA)
  b=$(oiiotool --hash "$out/build-avx2/$name" | grep SHA)
  if [ "$a" != "$b" ]; then
    echo "test-isa: $name differs between the default build and the AVX2 build" >&2
    exit 1
  fi
  frames=$((frames + 1))
done
[ "$frames" -gt 0 ] || { echo "test-isa: no frames rendered" >&2; exit 1; }
isa=AVX2; grep -qw avx512f /proc/cpuinfo && isa=AVX-512
echo "test-isa: $frames frames (RGBA and AOVs, float) identical from the default build ($isa kernels here) and the AVX2-only build"
