#!/bin/bash
# Scores the whole pipeline end to end on rendered stereo rooms: `rig process` on top.png +
# bottom.png (baseline from scene.json, else 0.20 m), then `rig eval` per room; mean over rooms.
# usage: evaluate_process.sh RIG ROOMS_DIR OUT_DIR [rig process options, e.g. --model M]
#   "{room}" in an option is replaced by the room's folder, e.g. --depth {room}/depth.exr runs
#   with the room's ground-truth depth.
# Prints one JSON line: rooms, normal MAE full/mid (degrees), refined and coarse reflectance
# sMSE full/mid, depth AbsRel mid. Rooms without bottom.png are skipped; each room's progress
# goes to OUT_DIR/<room>.log (shown if rig process fails).
set -euo pipefail
rig=${1:?rig binary}; rooms=${2:?rooms dir}; out=${3:?output dir}; shift 3
mkdir -p "$out"
for room in "$rooms"/*/; do
  room=${room%/}
  [[ -f "$room/bottom.png" ]] || continue
  name=$(basename "$room")
  baseline=0.2
  if [[ -f "$room/scene.json" ]]; then
    baseline=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("baseline", 0.2))' \
      "$room/scene.json")
  fi
  rm -rf "$out/$name"
  args=("${@//\{room\}/$room}")
  "$rig" process --quiet --top "$room/top.png" --bottom "$room/bottom.png" --baseline "$baseline" \
    "${args[@]}" --out "$out/$name" >"$out/$name.log" 2>&1 || { cat "$out/$name.log" >&2; exit 1; }
  "$rig" eval --gt "$room" --pred "$out/$name" --json "$out/$name.json" >/dev/null
done
/usr/bin/python3 "$(dirname "$0")/mean_scores.py" "$out" --process
