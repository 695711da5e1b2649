#!/usr/bin/python3
"""Means over rooms of `rig eval --json` files: one JSON line (evaluate_rooms.sh, evaluate_process.sh).

  mean_scores.py DIR            normal MAE and coarse reflectance sMSE (what `rig rnnet` writes)
  mean_scores.py DIR --process  also refined sMSE and depth AbsRel (what `rig process` writes)

Keys: rooms, normal_mae_deg_<region>, and reflectance_smse_<region> (coarse) or, with
--process, refined_smse_<region>, coarse_smse_<region>, depth_abs_rel_mid; region full / mid.
When every file has rig eval's split by surface (the truth has normals), also the mean part
of each surface in the full sMSE: reflectance_<surface>_smse_full (coarse) or, with --process,
refined_<surface>_smse_full; surface black, floor, ceiling, wall, other.
"""
import glob
import json
import sys


def main():
    folder = sys.argv[1]
    process = "--process" in sys.argv[2:]
    rows = [json.load(open(p)) for p in sorted(glob.glob(folder + "/*.json"))]
    if not rows:
        sys.exit(f"mean_scores: no rig eval JSON files in {folder}")
    mean = lambda values: sum(values) / len(values)
    out = {"rooms": len(rows)}
    for region in ("full", "mid"):
        out["normal_mae_deg_" + region] = round(mean([r["normal"]["mae_deg"][region] for r in rows]), 3)
        coarse = round(mean([r["reflectance"]["coarse"]["smse"][region] for r in rows]), 5)
        if process:
            out["refined_smse_" + region] = round(mean([r["reflectance"]["refined"]["smse"][region] for r in rows]), 5)
            out["coarse_smse_" + region] = coarse
        else:
            out["reflectance_smse_" + region] = coarse
    if process:
        out["depth_abs_rel_mid"] = round(mean([r["depth"]["mid"]["abs_rel"] for r in rows]), 4)
    scored, prefix = ("refined", "refined_") if process else ("coarse", "reflectance_")
    splits = [r["reflectance"][scored].get("smse_by_surface") for r in rows]
    if all(splits):
        for surface in splits[0]:
            out[f"{prefix}{surface}_smse_full"] = round(mean([s[surface]["smse_full"] for s in splits]), 5)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
