#!/usr/bin/python3
"""Writes the RN-Net golden test data (tests/rnnet/data): a tiny random-weight model file and
PyTorch's outputs for a formula-defined 4 x 128 x 256 input (the C++ test rebuilds the same
input from the same formula, so only the model and sampled outputs are committed).

  /usr/bin/python3 tools/rnnet/make_golden.py --out tests/rnnet/data
  /usr/bin/python3 tools/rnnet/make_golden.py --out tests/rnnet/data --members 2 --seed 6

With --members N > 1 the net has N reflectance decoders whose reflectances it averages
(merge_reflectance.py), written as tiny_ensemble.rnnet and tiny_ensemble_golden.json.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export  # noqa: E402
import rnnet_model  # noqa: E402

HEIGHT, WIDTH = 128, 256
SAMPLES = 384


def golden_input(h, w):
    """Smooth RGB in (0.1, 0.9) and depth in (0.5, 3.5) m; same formula as tests/rnnet."""
    y, x = np.meshgrid(np.arange(h, dtype=np.float64), np.arange(w, dtype=np.float64), indexing="ij")
    r = 0.5 + 0.4 * np.sin(0.07 * x + 0.13 * y)
    g = 0.5 + 0.4 * np.sin(0.05 * x - 0.11 * y + 1.0)
    b = 0.5 + 0.4 * np.cos(0.03 * x + 0.09 * y + 2.0)
    d = 2.0 + 1.5 * np.sin(0.021 * x) * np.cos(0.037 * y)
    return torch.from_numpy(np.stack([r, g, b, d]).astype(np.float32)).unsqueeze(0)


def summary(t):
    """Sampled values (flat HWC indices) and whole-tensor sums of an (1, 3, h, w) output."""
    hwc = t[0].permute(1, 2, 0).contiguous().flatten().double().numpy()
    idx = [(i * 7919 + 13) % hwc.size for i in range(SAMPLES)]
    return {"index": idx, "value": [float(hwc[i]) for i in idx], "sum": float(hwc.sum()),
            "sum_abs": float(np.abs(hwc).sum())}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--seed", type=int, default=4)
    p.add_argument("--members", type=int, default=1, help="reflectance decoders")
    args = p.parse_args()
    torch.set_grad_enabled(False)
    os.makedirs(args.out, exist_ok=True)
    config = dict(export.PRESETS["tiny"])
    name = "tiny"
    if args.members > 1:
        config["reflectance_members"] = args.members
        name = "tiny_ensemble"
    model = rnnet_model.RNNet(config)
    export.randomize(model, args.seed)
    model.eval()
    export.export_model_file(model, os.path.join(args.out, name + ".rnnet"))
    reflectance, normal = model(golden_input(HEIGHT, WIDTH))
    golden = {"height": HEIGHT, "width": WIDTH, "seed": args.seed, "torch": torch.__version__,
              "reflectance": summary(reflectance), "normal": summary(normal)}
    with open(os.path.join(args.out, name + "_golden.json"), "w") as f:
        json.dump(golden, f)


if __name__ == "__main__":
    main()
