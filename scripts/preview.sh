#!/usr/bin/env bash
# preview.sh OUT.png FRAME... : each frame composited over white paper, converted to
# sRGB with the shipped OCIO config, laid side by side. For looking at what we make.
set -euo pipefail
out=$1; shift
here=$(cd "$(dirname "$0")/.." && pwd)
args=(--colorconfig "$here/ocio/config.ocio")
for f in "$@"; do
  space="sRGB - Texture"; case "$f" in *.exr|*.EXR) space="ACEScg";; esac
  args+=("$f" --ch R,G,B,A --unpremult --colorconvert "$space" "sRGB - Texture" --premult
         --pattern constant:color=1,1,1,1 "$(oiiotool --info "$f" | awk '{print $3"x"$5}')" 4 --over --ch R,G,B)
done
[ $# -gt 1 ] && args+=(--mosaic "$#x1")
oiiotool "${args[@]}" -d uint8 -o "$out"
