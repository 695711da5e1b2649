#!/usr/bin/python3
"""Writes tests/rnnet_quality/data/depth_normals_golden.json: geometry.depth_normals on a small
formula-defined depth (a wave, a depth step and a hole), which the C++ twin must reproduce.

  /usr/bin/python3 tools/rnnet/make_depth_normal_golden.py --out tests/rnnet_quality/data
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import geometry  # noqa: E402

H, W = 16, 32


def golden_depth():
    """Same formula as tests/rnnet_quality/depth_normals_test.cpp (double, rounded to float)."""
    d = np.zeros((H, W), dtype=np.float64)
    for y in range(H):
        for x in range(W):
            d[y, x] = 2.0 + 0.5 * math.sin(0.4 * x) * math.cos(0.3 * y) + (1.0 if x >= 20 else 0.0)
    d[5, 7] = 0.0
    return d.astype(np.float32)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    n = geometry.depth_normals(torch.from_numpy(golden_depth())[None, None])[0].permute(1, 2, 0)
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "depth_normals_golden.json")
    with open(path + ".tmp", "w") as f:
        json.dump({"height": H, "width": W, "normals_hwc": [round(float(v), 7) for v in n.flatten()]}, f)
    os.replace(path + ".tmp", path)


if __name__ == "__main__":
    main()
