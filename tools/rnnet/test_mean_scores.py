#!/usr/bin/python3
"""Tests of mean_scores.py on hand-made rig eval JSON files (ctest -L training)."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def eval_json(mae, coarse, refined, black=None):
    refl = {"coarse": {"smse": {"full": coarse, "mid": coarse}},
            "refined": {"smse": {"full": refined, "mid": refined}}}
    if black is not None:
        for name, value in (("coarse", coarse), ("refined", refined)):
            refl[name]["smse_by_surface"] = {"black": {"smse_full": black * value},
                                             "floor": {"smse_full": (1 - black) * value}}
    return {"normal": {"mae_deg": {"full": mae, "mid": mae}}, "reflectance": refl,
            "depth": {"mid": {"abs_rel": 0.02}}}


def run(folder, *flags):
    out = subprocess.run([sys.executable, os.path.join(HERE, "mean_scores.py"), folder, *flags],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    with tempfile.TemporaryDirectory() as folder:
        for i, (mae, coarse, refined) in enumerate([(2.0, 0.004, 0.003), (4.0, 0.008, 0.005)]):
            with open(f"{folder}/seed{i}.json", "w") as f:
                json.dump(eval_json(mae, coarse, refined, black=0.25 * (i + 1)), f)
        plain = run(folder)
        assert plain["rooms"] == 2 and plain["normal_mae_deg_full"] == 3.0, plain
        assert plain["reflectance_smse_full"] == 0.006, plain
        # black parts 0.25 * 0.004 and 0.5 * 0.008: mean 0.0025
        assert plain["reflectance_black_smse_full"] == 0.0025, plain
        assert plain["reflectance_floor_smse_full"] == 0.0035, plain
        process = run(folder, "--process")
        assert process["refined_smse_full"] == 0.004, process
        assert process["refined_black_smse_full"] == round((0.25 * 0.003 + 0.5 * 0.005) / 2, 5), process
        # A file without the split (truth without normals): no surface keys at all.
        with open(f"{folder}/seed9.json", "w") as f:
            json.dump(eval_json(3.0, 0.006, 0.004), f)
        mixed = run(folder)
        assert mixed["rooms"] == 3 and not any("black" in k for k in mixed), mixed
    print("test_mean_scores: ok")


if __name__ == "__main__":
    main()
