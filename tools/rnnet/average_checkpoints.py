#!/usr/bin/python3
"""Weighted average of RN-Net checkpoints in weight space (every float tensor: weights and
BatchNorm statistics), the way v4 was made from v3 and a fine-tune of it.

  /usr/bin/python3 tools/rnnet/average_checkpoints.py --out avg.pt A.pt B.pt:3 C.pt

Each input is PATH or PATH:WEIGHT (default weight 1); weights are normalised to sum to 1. All
checkpoints must come from the same config (same tensor names and shapes). Averaging checkpoints
of one run (stochastic weight averaging, Izmailov et al. 2018) smooths the run's checkpoint-to-
checkpoint noise; averaging a fine-tune with its start (Wortsman et al., CVPR 2022) keeps part
of what the start did better. Written to OUT.partial and renamed into place.
"""
import argparse
import os
import sys

import torch


def parse_input(text):
    path, sep, weight = text.rpartition(":")
    if sep and path and not os.path.isfile(text):
        try:
            return path, float(weight)
        except ValueError:
            pass
    return text, 1.0


def average(checkpoints, weights):
    """{"config", "state_dict"} averaging the float tensors of checkpoints with weights."""
    if not checkpoints or len(checkpoints) != len(weights):
        raise ValueError("need one weight per checkpoint")
    if any(w < 0 for w in weights) or sum(weights) <= 0:
        raise ValueError("weights must be >= 0 with a positive sum")
    total = float(sum(weights))
    first = checkpoints[0]["state_dict"]
    out = {}
    for name, tensor in first.items():
        for c in checkpoints[1:]:
            other = c["state_dict"].get(name)
            if other is None or other.shape != tensor.shape:
                raise ValueError("checkpoints differ at %s" % name)
        if tensor.is_floating_point():
            # float32 sums in input order: what the shipped v4 was made with, bit for bit
            acc = tensor.float() * (weights[0] / total)
            for c, w in zip(checkpoints[1:], weights[1:]):
                acc += c["state_dict"][name].float() * (w / total)
            out[name] = acc
        else:
            out[name] = tensor.clone()  # counters such as num_batches_tracked: the first's
    if any(set(c["state_dict"]) != set(first) for c in checkpoints[1:]):
        raise ValueError("checkpoints have different tensors")
    return {"config": checkpoints[0]["config"], "state_dict": out}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("inputs", nargs="+", help="PATH or PATH:WEIGHT")
    args = p.parse_args()
    parsed = [parse_input(t) for t in args.inputs]
    checkpoints = []
    for path, _ in parsed:
        try:
            checkpoints.append(torch.load(path, map_location="cpu"))
        except Exception as e:  # noqa: BLE001 - any unreadable file is the same error for the user
            sys.exit("average_checkpoints: cannot read checkpoint %s: %s" % (path, e))
        if not isinstance(checkpoints[-1], dict) or "state_dict" not in checkpoints[-1]:
            sys.exit("average_checkpoints: %s is not an RN-Net checkpoint (no state_dict)" % path)
    try:
        result = average(checkpoints, [w for _, w in parsed])
    except ValueError as e:
        sys.exit("average_checkpoints: %s" % e)
    partial = args.out + ".partial"
    torch.save(result, partial)
    os.replace(partial, args.out)


if __name__ == "__main__":
    main()
