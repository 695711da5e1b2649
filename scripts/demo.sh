#!/usr/bin/env bash
# The main job on the embedded default: set up, build, render a demo room with `rig synth`
# (seed 1, 512x1024: the stand-in for a capture) and run the whole pipeline on it with
# `rig process`, writing out/demo/room (the rendered pair and its ground truth) and
# out/demo/result (depth, normals, reflectance, shading, illumination maps, inserts, preview).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build -j "$(nproc)" --target rig
rig=./build/tools/rig/rig
out=out/demo
rm -rf "$out"
mkdir -p "$out"
"$rig" synth --seed 1 --size 512x1024 --out "$out/room"
"$rig" process --top "$out/room/top.png" --bottom "$out/room/bottom.png" \
  --hdr "$out/room/top.exr" --baseline 0.2 --out "$out/result"
"$rig" eval --gt "$out/room" --pred "$out/result" --json "$out/eval.json" | tail -n 16
echo "demo: results in $out/result (look at $out/result/preview.png), ground truth in $out/room"
