#!/bin/bash
# Scores a model on rendered rooms: `rig rnnet` then `rig eval` per room, mean over rooms.
# usage: evaluate_rooms.sh RIG ROOMS_DIR OUT_DIR [rig rnnet options, e.g. --float or --model M]
# Prints one JSON line: rooms, normal MAE full/mid (degrees), reflectance sMSE full/mid.
set -euo pipefail
rig=${1:?rig binary}; rooms=${2:?rooms dir}; out=${3:?output dir}; shift 3
mkdir -p "$out"
for room in "$rooms"/seed*; do
  [[ -f "$room/reflectance.png" ]] || continue
  name=$(basename "$room")
  "$rig" rnnet --top "$room/top.png" --depth "$room/depth.exr" "$@" --out "$out/$name" >/dev/null
  "$rig" eval --gt "$room" --pred "$out/$name" --json "$out/$name.json" >/dev/null
done
/usr/bin/python3 "$(dirname "$0")/mean_scores.py" "$out"
