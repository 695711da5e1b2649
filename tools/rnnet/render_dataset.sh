#!/bin/bash
# Renders RN-Net training/validation rooms with `rig synth` (one folder per seed, skips finished ones).
# usage: render_dataset.sh RIG OUTDIR FIRST_SEED LAST_SEED [SIZE] [SUPERSAMPLE] [stereo|mono] [STYLE] [matte|specular|matte-sun|specular-sun|specular-sun-tall|specular-dark-floor]
# STYLE is rig synth --style: classic (default), dark (dark modern interiors), classroom or noir (dark with
# floor-to-ceiling wardrobes, mostly black furniture); "specular"
# renders with rig synth --specular (clear-coat reflections; default matte); "matte-sun" and
# "specular-sun" add rig synth --sun (sun patches through the windows, in the true shading);
# "specular-sun-tall" adds --sun-tall-window too (the sun's window a glazed door, the patch up a wall);
# "specular-dark-floor" is --specular --dark-floor (dark varnished wood floors).
# With "stereo", bottom.png is kept and our own stereo depth of the pair (`rig depth`, what
# `rig process` feeds RN-Net) is written as depth_stereo.exr: training can take it as input
# (train.py --stereo) and tools/rnnet/evaluate_process.sh scores rig process end to end.
# Keeps only what training reads (top.png, top.exr, depth.exr, normal.exr, reflectance.exr,
# scene.json) so 400 rooms at 256x512 stay under 2 GB; data never goes into the repository.
# top.exr is the linear render before 8-bit clipping: training tone-maps it (train.py --tone).
set -euo pipefail
rig=${1:?rig binary}; out=${2:?output dir}; first=${3:?first seed}; last=${4:?last seed}
size=${5:-256x512}; supersample=${6:-2}; stereo=${7:-}; style=${8:-classic}; finish=${9:-matte}
finish_flag=()
case "$finish" in
  matte) ;;
  specular) finish_flag=(--specular) ;;
  matte-sun) finish_flag=(--sun) ;;
  specular-sun) finish_flag=(--specular --sun) ;;
  specular-sun-tall) finish_flag=(--specular --sun --sun-tall-window) ;;
  specular-dark-floor) finish_flag=(--specular --dark-floor) ;;
  *) echo "render_dataset.sh: finish '$finish' is not matte, specular, matte-sun, specular-sun, specular-sun-tall or specular-dark-floor" >&2; exit 2 ;;
esac
mkdir -p "$out"
for ((seed = first; seed <= last; seed++)); do
  dir="$out/$(printf 'seed%05d' "$seed")"
  [[ -f "$dir/reflectance.exr" ]] && continue
  rm -rf "$dir" "$dir.partial"
  "$rig" synth --seed "$seed" --size "$size" --supersample "$supersample" --style "$style" \
    "${finish_flag[@]}" --threads 2 --out "$dir"
  rm -f "$dir"/bottom.exr "$dir"/shading.exr
  if [[ "$stereo" == stereo ]]; then
    baseline=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["baseline"])' "$dir/scene.json")
    "$rig" depth --top "$dir/top.png" --bottom "$dir/bottom.png" --baseline "$baseline" --out "$dir/.depth"
    mv "$dir/.depth/depth.exr" "$dir/depth_stereo.exr"
    rm -rf "$dir/.depth"
  else
    rm -f "$dir"/bottom.png
  fi
done
