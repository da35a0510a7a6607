#!/usr/bin/env bash
# Regenerates the README pictures in docs/images/ with the tool itself, at full
# resolution: the demo's last frame; a drop and a stroke on each paper at the default
# settings; wet-in-wet; the light fringe; the dark rim. The inputs are made by
# scripts/make-demo.py (sequences/gallery/); each picture's command is the one the
# README shows next to it.  Run after a build:  bash scripts/make-gallery.sh
set -euo pipefail
cd "$(dirname "$0")/.."
ink=./build/inkplay
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/images
g=sequences/gallery

last() {  # last NAME ARGS...: runs inkplay ARGS -o $work/NAME.#.exr, leaves the last frame as $work/NAME.exr
  local name=$1; shift
  mkdir -p "$work/$name"
  $ink "$@" -o "$work/$name/f.#.exr" -q
  mv "$(ls "$work/$name"/f.*.exr | tail -n 1)" "$work/$name.exr"
}
# A drop until dry: the dab once, 2000 steps, one frame.
drop() { local name=$1; shift; last "$name" $g/dab.tif --set simStepExit=1 --set stepsPerFrame=2000 "$@"; }

# The demo, as Quick start renders it.
last demo sequences/demo/config.txt
scripts/preview.sh docs/images/demo.png "$work/demo.exr"

# Each paper at the defaults: a drop, and a stroke laid a segment a frame.
for paper in xuan sized-xuan cold-press hot-press; do
  drop "drop-$paper" --set paper=$paper
  last "stroke-$paper" $g/stroke_01.tif --set stepsPerFrame=20 --set simStepExit=100 --set paper=$paper
  scripts/preview.sh "docs/images/paper-$paper.png" "$work/drop-$paper.exr" "$work/stroke-$paper.exr"
done

# Each paper's fibres (--aov grain) at 100 %: 300x200 sites of each preset, side by side.
oiiotool --create 300x200 4 -d uint8 -o "$work/blank.tif"
grains=()
for paper in xuan sized-xuan cold-press hot-press; do
  $ink "$work/blank.tif" --set simStepExit=1 --set stepsPerFrame=1 --set paper=$paper --aov grain \
    --set alumTexture="$work/alum-$paper.tif" --set pinningTexture="$work/pin-$paper.tif" -o "$work/grain-$paper.#.exr" -q 2>/dev/null
  oiiotool "$work/grain-$paper.0001.exr" --ch grain.Y --chnames Y -d uint8 -o "$work/grain-$paper.png"
  grains+=("$work/grain-$paper.png")
done
oiiotool "${grains[@]}" --mosaic:pad=4 4x1 -d uint8 -o docs/images/grain.png

# Wet-in-wet: a warm colour dropped into a wash that is still wet (frame 20 of 10 steps).
last wet $g/wet_01.tif --set stepsPerFrame=10 --set simStepExit=200
scripts/preview.sh docs/images/wet-in-wet.png "$work/wet.exr"

# The light fringe: strong hindrance (MoXi), slow water leaves its pigment behind;
# left the default, right varsigma 0.3 and gamma 0.9.
drop fringe0
drop fringe1 --set varsigma=0.3 --set gamma=0.9
scripts/preview.sh docs/images/fringe.png "$work/fringe0.exr" "$work/fringe1.exr"

# Pigments (docs/pigments.md): granulation, a backrun, dry-brush.
pigments() {
  # Granulation: the wash dried in ultramarine without its granularity (left) and as
  # Curtis has it (0.91, right), on cold-press.
  local own=$g/pigments.txt
  # (epsilonRelief 0 for both: a palette without granulation keeps the relief's
  # uneven drying, which would show the paper too.)
  last smooth $own $g/wet_01.tif --set simStepExit=1 --set stepsPerFrame=3000 --set paper=cold-press --set pigments=smooth-ultramarine --set epsilonRelief=0
  last granular $own $g/wet_01.tif --set simStepExit=1 --set stepsPerFrame=3000 --set paper=cold-press --set pigments=french-ultramarine
  scripts/preview.sh docs/images/granulation.png "$work/smooth.exr" "$work/granular.exr"
  # A backrun: clear water with much water dropped into the wash 500 steps later, dried
  # (left the default dyes, right ultramarine).
  last bloom $g/bloom_01.exr --set stepsPerFrame=500 --set simStepExit=10
  last bloom-blue $g/bloom_01.exr --set stepsPerFrame=500 --set simStepExit=10 --set pigments=french-ultramarine
  scripts/preview.sh docs/images/backrun.png "$work/bloom.exr" "$work/bloom-blue.exr"
  # Dry-brush on cold-press: the dab with a dry brush (waterAmount 0.3, left) and a
  # loaded one (2.5, right), dryBrushWater 1.
  drop dry0 --set paper=cold-press --set dryBrushWater=1 --set waterAmount=0.3
  drop dry1 --set paper=cold-press --set dryBrushWater=1
  scripts/preview.sh docs/images/dry-brush.png "$work/dry0.exr" "$work/dry1.exr"
}

# The dark rim: boundary evaporation 0 (left), the default 0.02, and 0.05 (right).
drop rim0 --set epsilonB=0
drop rim1
drop rim2 --set epsilonB=0.05
scripts/preview.sh docs/images/rim.png "$work/rim0.exr" "$work/rim1.exr" "$work/rim2.exr"

pigments

# A moving shot (README "Moving shots"): the Blender scene of the tests, 24 frames, the
# sphere crossing, the camera panning 2 px a frame; frame 24 in accumulate (left: every
# past frame stamped on one sheet) and in follow (right: the paper and its ink carried
# along the render's Vector pass). Needs Blender (scripts/install-deps.sh --test).
blender -b -P tests/blender/scene.py -- "$work/shot" --frames 24 --size 320x180 --pan 2 > "$work/blender.log" 2>&1
last accumulate "$work/shot/shot.#.exr" --set stepsPerFrame=10 --set motionVectors=blender
last follow "$work/shot/shot.#.exr" --set stepsPerFrame=10 --set motionVectors=blender --set temporal=follow
scripts/preview.sh docs/images/moving-shot.png "$work/accumulate.exr" "$work/follow.exr"

# A write-on (README "Write-ons"): a line drawn over 8 frames, each frame the whole line
# so far; left the render's last frame, then follow (each site inked once) and
# accumulate (every frame deposits again where it covers).
last writeon-follow $g/writeon_%02d.tif --set temporal=follow --set stepsPerFrame=10 --set simStepExit=60
last writeon-accumulate $g/writeon_%02d.tif --set stepsPerFrame=10 --set simStepExit=60
scripts/preview.sh docs/images/write-on.png $g/writeon_08.tif "$work/writeon-follow.exr" "$work/writeon-accumulate.exr"

# Directing the look (README "Directing the look"): one frame of the same scene, its
# Cryptomatte as Blender wrote it; left at the defaults, right the sphere given much
# water and the cylinder little (object lines, blended by the Cryptomatte's coverage).
blender -b -P tests/blender/scene.py -- "$work/still" --frames 1 --size 320x180 > "$work/blender-still.log" 2>&1
last plain "$work/still/shot.#.exr" --set stepsPerFrame=400
last directed "$work/still/shot.#.exr" --set stepsPerFrame=400 --set "object waterAmount=hero_sphere,6,prop_cylinder,0.6"
scripts/preview.sh docs/images/directed.png "$work/plain.exr" "$work/directed.exr"

echo "make-gallery: wrote $(ls docs/images | tr '\n' ' ')"
