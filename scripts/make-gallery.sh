#!/usr/bin/env bash
# Regenerates the README pictures in docs/images/ with the tool itself: the demo's
# last frame, and one image per effect of the model, each from sequences/gallery/
# dab.tif with the parameters named below (printed in the README too).
# Run after a build:  bash scripts/make-gallery.sh
set -euo pipefail
cd "$(dirname "$0")/.."
ink=./build/inkplay
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/images
grain=$PWD/sequences/demo/graintexture.tif

render() {  # render NAME STEPS --set ...: the dab after STEPS steps, to $work/NAME.exr
  local name=$1 steps=$2; shift 2
  $ink sequences/gallery/dab.tif -o "$work/$name.#.exr" -q --set simStepExit="$steps" \
    --set grainTexture="$grain" --set alumTexture="$work/alum.tif" --set pinningTexture="$work/pin.tif" "$@"
  printf -v last '%04d' "$steps"
  mv "$work/$name.$last.exr" "$work/$name.exr"
}

# The demo, as Quick start renders it.
mkdir -p "$work/demo"
$ink sequences/demo/config.txt -o "$work/demo/ink.#.exr" -q
scripts/preview.sh docs/images/demo.png "$work/demo/ink.0075.exr"

# Complex flow pattern: fluent water on strongly blocking grain, pigment carried far.
render flow 300 --set q1=0.03 --set q3=0.05 --set k1=-0.4 --set k2=1.2 --set waterAmount=4 --set omega=1.5 \
  --set epsilonS=0.0005 --set gamma=0 --set varsigma=0.002 --set pfBackDistribution=5
scripts/preview.sh docs/images/flow.png "$work/flow.exr"

# Light fringe: strong hindrance, slow water leaves its pigment behind.
render fringe 300 --set varsigma=0.3 --set gamma=0.9
scripts/preview.sh docs/images/fringe.png "$work/fringe.exr"

# Boundary darkening: epsilonB 0 (left) against 0.8 (right).
render dark0 300 --set epsilonB=0
render dark1 300 --set epsilonB=0.8
scripts/preview.sh docs/images/darkening.png "$work/dark0.exr" "$work/dark1.exr"

# Toes: smooth fronts with q3 = 0 (left, MoXi's published smooth case) against the
# pinning texture with gluey ink (right: q3 0.5, glueAmount 0.5).
render toes0 300 --set q3=0
render toes1 300 --set q3=0.5 --set glueAmount=0.5
scripts/preview.sh docs/images/toes.png "$work/toes0.exr" "$work/toes1.exr"

echo "make-gallery: wrote $(ls docs/images | tr '\n' ' ')"
