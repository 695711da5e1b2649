#!/usr/bin/python3
"""Merges RN-Net checkpoints that share one encoder into one net with several reflectance
decoders, whose reflectances it averages (an ensemble at the cost of the extra decoders only).

  /usr/bin/python3 tools/rnnet/merge_reflectance.py --out merged.pt v6.pt train-v23/final.pt

The first checkpoint gives the encoders, the normal decoders and the first reflectance
decoders; every further one must be a fine-tune of it with `train.py --reflectance-only`, i.e.
equal to it bit for bit outside the two nets' reflectance decoders (checked: an ensemble of
decoders on a different encoder would be another net). The output's config has
"reflectance_members": N; export.py writes it as one model file, which the C++ runtime and the
quantizer run like any other graph (the mean is a fixed float 1x1 convolution after the
sigmoids). Averaging outputs rather than weights keeps what each decoder learnt where the others
did not (weight averages of such fine-tunes sit between them, docs/rnnet-training.md step 3q).
Written to OUT.partial and renamed into place.
"""
import argparse
import os
import sys

import torch

NETS = ("full", "quarter")


def is_reflectance_decoder(name):
    return any(name.startswith("%s.reflectance." % net) for net in NETS)


def merge(checkpoints):
    """{"config", "state_dict"} of the ensemble of the checkpoints' reflectance decoders."""
    if not checkpoints:
        raise ValueError("no checkpoints")
    base = checkpoints[0]
    config = dict(base["config"])
    if config.get("reflectance_members", 1) != 1:
        raise ValueError("the first checkpoint is already an ensemble")
    state = base["state_dict"]
    merged = {name: t.clone() for name, t in state.items()}
    for index, other in enumerate(checkpoints[1:], start=1):
        if other["config"] != base["config"]:
            raise ValueError("checkpoint %d has another config than the first" % (index + 1))
        theirs = other["state_dict"]
        if set(theirs) != set(state):
            raise ValueError("checkpoint %d has other tensors than the first" % (index + 1))
        for name, tensor in state.items():
            if is_reflectance_decoder(name):
                net, _, rest = name.partition(".reflectance.")
                merged["%s.reflectance_more.%d.%s" % (net, index - 1, rest)] = theirs[name].clone()
            elif not torch.equal(theirs[name], tensor):
                raise ValueError("checkpoint %d differs from the first at %s: the members must share "
                                 "the first's encoder and normal decoder (train.py --reflectance-only "
                                 "--resume FIRST)" % (index + 1, name))
    config["reflectance_members"] = len(checkpoints)
    return {"config": config, "state_dict": merged}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("checkpoints", nargs="+", help="the base checkpoint, then its decoder fine-tunes")
    args = p.parse_args()
    loaded = []
    for path in args.checkpoints:
        try:
            c = torch.load(path, map_location="cpu")
        except Exception as e:  # noqa: BLE001 - any unreadable file is the same error for the user
            sys.exit("merge_reflectance: cannot read checkpoint %s: %s" % (path, e))
        if not isinstance(c, dict) or "state_dict" not in c or "config" not in c:
            sys.exit("merge_reflectance: %s is not an RN-Net checkpoint (no config/state_dict)" % path)
        loaded.append(c)
    try:
        result = merge(loaded)
    except ValueError as e:
        sys.exit("merge_reflectance: %s" % e)
    partial = args.out + ".partial"
    torch.save(result, partial)
    os.replace(partial, args.out)


if __name__ == "__main__":
    main()
