#!/usr/bin/env bash
# CI stage: builds the libFuzzer targets with clang (AddressSanitizer on) and runs
# each for FUZZ_SECONDS (default 60), seeded from the demo's config and frames.
# Any crash, leak, hang (>10 s per input) or huge allocation fails the stage; the
# input that did it is left in build-fuzz/ (crash-*, timeout-*, oom-*).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build-fuzz/CMakeCache.txt ] || CC=clang CXX=clang++ cmake -S . -B build-fuzz "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=OFF -DINKPLAY_FUZZ=ON \
  -DINKPLAY_SANITIZE=address,fuzzer-no-link
cmake --build build-fuzz -j "$(nproc)" --target fuzz_config fuzz_frame_reader

seeds=$(mktemp -d)
trap 'rm -rf "$seeds"' EXIT
mkdir -p "$seeds/config" "$seeds/frames"
cp sequences/demo/config.txt "$seeds/config/"
printf 'omega, 3\ninitialVelocity; 1\nq 2, x\n' > "$seeds/config/bad.txt"
cp sequences/gallery/dab.tif "$seeds/frames/"
cp tests/fuzz/regressions/* "$seeds/frames/"  # inputs that once hung or crashed the reader
oiiotool sequences/demo/stroke_01.tif --resize 64x52 -d half --compression zip -o "$seeds/frames/small.exr"
oiiotool sequences/demo/stroke_01.tif --resize 64x52 -d float --compression piz --tile 16 16 -o "$seeds/frames/tiled.exr"

cd build-fuzz
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
for target in fuzz_config fuzz_frame_reader; do
  corpus=$seeds/config
  [ "$target" = fuzz_frame_reader ] && corpus=$seeds/frames
  echo "fuzz: $target for ${seconds}s"
  ./tests/fuzz/$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=3000 -max_len=200000 \
    -print_final_stats=1 "$corpus" 2>&1 | tail -n 12  # pipefail: a finding fails the stage
done
echo "fuzz: no crashes"
