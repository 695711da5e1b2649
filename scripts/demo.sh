#!/usr/bin/env bash
# The main job on the embedded default: set up, build, render a demo room with `rig synth`
# and write it to out/demo-room (later stages of the pipeline will run on it as they land).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build -j "$(nproc)" --target rig
out=out/demo-room
rm -rf "$out"
mkdir -p out
./build/tools/rig/rig synth --seed 1 --size 512x1024 --out "$out"
echo "demo: results in $out (top.png, bottom.png, depth.exr, normal.png, reflectance.png, scene.json)"
