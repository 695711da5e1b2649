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
/usr/bin/python3 - "$out" <<'PY'
import glob, json, sys
rows = [json.load(open(p)) for p in sorted(glob.glob(sys.argv[1] + "/seed*.json"))]
mean = lambda values: sum(values) / len(values)
out = {"rooms": len(rows)}
for region in ("full", "mid"):
    out["normal_mae_deg_" + region] = round(mean([r["normal"]["mae_deg"][region] for r in rows]), 3)
    out["reflectance_smse_" + region] = round(mean([r["reflectance"]["coarse"]["smse"][region] for r in rows]), 5)
print(json.dumps(out))
PY
