#!/bin/bash
# Renders RN-Net training/validation rooms with `rig synth` (one folder per seed, skips finished ones).
# usage: render_dataset.sh RIG OUTDIR FIRST_SEED LAST_SEED [SIZE] [SUPERSAMPLE]
# Keeps only what training reads (top.png, depth.exr, normal.exr, reflectance.exr, scene.json)
# so 400 rooms stay well under 1 GB; data never goes into the repository.
set -euo pipefail
rig=${1:?rig binary}; out=${2:?output dir}; first=${3:?first seed}; last=${4:?last seed}
size=${5:-256x512}; supersample=${6:-2}
mkdir -p "$out"
for ((seed = first; seed <= last; seed++)); do
  dir="$out/$(printf 'seed%05d' "$seed")"
  [[ -f "$dir/reflectance.exr" ]] && continue
  rm -rf "$dir" "$dir.partial"
  "$rig" synth --seed "$seed" --size "$size" --supersample "$supersample" --threads 2 --out "$dir"
  rm -f "$dir"/bottom.exr "$dir"/bottom.png "$dir"/shading.exr "$dir"/top.exr
done
