#!/usr/bin/python3
"""Trains RN-Net on `rig synth` rooms (CPU, time-budgeted, curriculum from small to full size).

  /usr/bin/python3 tools/rnnet/train.py --data /work/data/synth-train --out /work/data/train-v1 \
      --minutes 70

Writes OUT/checkpoint.pt ({"config", "state_dict", "step", ...}, what export.py --checkpoint
reads) every --save-minutes and at the end, and OUT/log.jsonl (one line per logged step).
The schedule is by wall time, so it fits a shared machine: the first --small-fraction of the
budget trains on renders down-sampled by 2 (the curriculum's small stage), the rest at the
render size; the learning rate follows a cosine from --lr to 5% of it over the budget.
Losses (issue 4): reflectance ||sR - R*||^2 + ||s grad R - grad R*||_1 with the least-squares
scale s per image; normals -N.N* + ||grad N - grad N*||_1.
"""
import argparse
import json
import math
import os
import sys
import time

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import rnnet_model  # noqa: E402

# The shipped architecture: export.py's "shipped" widths with the quarter net's deepest stage
# at 128 (2.9 M parameters, so float + int8 files stay under 20 MB), 7 input channels (sRGB,
# depth, the normal from the depth), and the bases (depth normal, colour) the nets correct.
CONFIG = {
    "full": {"widths": [8, 16, 32, 64, 128], "out": 8, "blocks": [1, 1, 1, 1]},
    "quarter": {"widths": [32, 32, 64, 128, 128], "out": 16, "blocks": [2, 2, 2, 2]},
    "input_channels": 7,
    "input_scale": [1.0, 1.0, 1.0, 0.25, 1.0, 1.0, 1.0],
    "input_shift": [0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
    "normal_base": {"channels": [4, 5, 6], "gain": 1.0},
    "reflectance_base": {"channels": [0, 1, 2], "gain": 4.0, "offset": -2.0},
    "colour": "srgb",
    "reflectance": "srgb",
}


def gradients(t):
    return t[:, :, :, 1:] - t[:, :, :, :-1], t[:, :, 1:, :] - t[:, :, :-1, :]


def reflectance_loss(pred, target):
    s = (pred * target).sum(dim=(1, 2, 3), keepdim=True) / torch.clamp((pred * pred).sum(dim=(1, 2, 3), keepdim=True), min=1e-6)
    scaled = s * pred
    gx, gy = gradients(scaled)
    tx, ty = gradients(target)
    return ((scaled - target) ** 2).mean() + (gx - tx).abs().mean() + (gy - ty).abs().mean()


def normal_loss(pred, target):
    gx, gy = gradients(pred)
    tx, ty = gradients(target)
    return -(pred * target).sum(dim=1).mean() + (gx - tx).abs().mean() + (gy - ty).abs().mean()


def training_loss(refl, refl_t, normal, normal_t, normal_weight):
    """(loss, reflectance loss, normal loss): the step's objective is the reflectance loss plus
    normal_weight times the normal loss (--normal-weight)."""
    lr_loss = reflectance_loss(refl, refl_t)
    ln_loss = normal_loss(normal, normal_t)
    return lr_loss + normal_weight * ln_loss, lr_loss, ln_loss


def zero_heads(model):
    """Start from the bases exactly (normal from the depth, reflectance from the colour): the
    decoders' output convolutions start at zero (their gradients are not zero, so they learn)."""
    with torch.no_grad():
        for net in (model.full, model.quarter):
            for decoder in (net.normal, net.reflectance):
                decoder.head.weight.zero_()
                decoder.head.bias.zero_()


def hold_all_but_reflectance(model):
    """--reflectance-only: only the reflectance decoders learn; the encoders and the normal
    decoders keep the resumed model's weights, so its normals stay exactly as they were (step
    3k of docs/rnnet-training.md: every full fine-tune cost the lrg360 bedroom its normals,
    and a heavier normal loss did not hold them). The whole model stays in eval mode, so every
    BatchNorm normalises with its running statistics: the trained function is the exported one
    (the model file folds BatchNorm with those statistics), and the frozen part's statistics do
    not drift. Returns the parameters to optimise: both nets' reflectance decoders, which
    nothing on the normals' path reads."""
    for q in model.parameters():
        q.requires_grad_(False)
    trained = [q for net in (model.full, model.quarter) for q in net.reflectance.parameters()]
    for q in trained:
        q.requires_grad_(True)
    model.eval()
    return trained


def save(path, model, extra):
    tmp = path + ".tmp"
    torch.save({"config": model.config, "state_dict": model.state_dict(), **extra}, tmp)
    os.replace(tmp, path)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True, nargs="+",
                   help="folder(s) of rendered rooms (render_dataset.sh); rooms with depth_stereo.exr "
                        "can train on our stereo depth (--stereo)")
    p.add_argument("--weights", type=float, nargs="+",
                   help="share of samples per --data folder (default: every room equally often)")
    p.add_argument("--out", required=True)
    p.add_argument("--minutes", type=float, default=70.0, help="wall-time budget")
    p.add_argument("--small-fraction", type=float, default=0.5)
    p.add_argument("--batch-small", type=int, default=4)
    p.add_argument("--batch-full", type=int, default=2)
    p.add_argument("--lr", type=float, default=2e-3)
    p.add_argument("--save-minutes", type=float, default=5.0)
    p.add_argument("--min-rooms", type=int, default=8)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=1,
                   help="1 is far faster than 2 on a loaded 2-core machine (OpenMP barriers)")
    p.add_argument("--resume", help="checkpoint to start from")
    p.add_argument("--recolour", type=float, default=0.0,
                   help="share of samples recoloured (dataset.recolour: greyer, darker rooms, other light)")
    p.add_argument("--stereo", type=float, default=0.0,
                   help="share of samples with depth_stereo.exr that take it as input")
    p.add_argument("--exposure", type=float, nargs=2, default=[-0.7, 0.7], metavar=("LOW", "HIGH"),
                   help="log exposure range of the linear image")
    p.add_argument("--tone", type=float, default=0.0,
                   help="share of samples tone-mapped by a filmic curve instead of sRGB (dataset.filmic_tone)")
    p.add_argument("--tone-mid", type=float, nargs=2, default=[-0.6, 0.6], metavar=("LOW", "HIGH"),
                   help="range of the filmic curve's middle, stops from middle grey")
    p.add_argument("--patch", type=float, default=0.0,
                   help="share of samples with a sun patch or shadow on a wall or the floor (dataset.light_patch)")
    p.add_argument("--depth-errors", type=float, default=0.0,
                   help="share of samples whose input depth gets stereo-like errors (dataset.stereo_errors)")
    p.add_argument("--normal-weight", type=float, default=1.0,
                   help="weight of the normal loss against the reflectance loss (3 did not hold the "
                        "lrg360 bedroom's normals in step 3k of docs/rnnet-training.md)")
    p.add_argument("--tone-width", type=float, nargs=2, default=[1.5, 2.1], metavar=("LOW", "HIGH"),
                   help="range of the filmic curve's width, stops")
    p.add_argument("--reflectance-only", action="store_true",
                   help="train the reflectance decoders only, all BatchNorms on their running "
                        "statistics: the normals stay the resumed model's (needs --resume)")
    args = p.parse_args()
    if args.reflectance_only and not args.resume:
        p.error("--reflectance-only needs --resume (a model whose normals to keep)")
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    os.makedirs(args.out, exist_ok=True)
    generator = torch.Generator().manual_seed(args.seed)

    model = rnnet_model.RNNet(CONFIG)
    zero_heads(model)
    if args.resume:
        model.load_state_dict(torch.load(args.resume, map_location="cpu")["state_dict"])
    if args.reflectance_only:
        trained = hold_all_but_reflectance(model)
    else:
        model.train()
        trained = list(model.parameters())
    optimizer = torch.optim.Adam(trained, lr=args.lr)
    try:
        pool = dataset.RoomPool(args.data, args.weights)
    except ValueError as e:
        p.error(str(e))
    while pool.refresh() < args.min_rooms:
        time.sleep(10)

    log = open(os.path.join(args.out, "log.jsonl"), "a")
    ckpt = os.path.join(args.out, "checkpoint.pt")
    budget = args.minutes * 60.0
    start = time.time()
    last_save = last_refresh = start
    step = 0
    sums = {"refl": 0.0, "normal": 0.0, "n": 0}
    while True:
        elapsed = time.time() - start
        if elapsed >= budget:
            break
        if time.time() - last_refresh > 60:
            pool.refresh()
            last_refresh = time.time()
        progress = elapsed / budget
        lr = args.lr * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * progress)))
        for group in optimizer.param_groups:
            group["lr"] = lr
        small = progress < args.small_fraction
        x, refl_t, normal_t = dataset.augmented_batch(pool, args.batch_small if small else args.batch_full,
                                                      2 if small else 1, generator,
                                                      recolour_probability=args.recolour,
                                                      stereo_probability=args.stereo,
                                                      exposure_range=args.exposure,
                                                      tone_probability=args.tone,
                                                      tone_mid_range=args.tone_mid,
                                                      tone_width_range=args.tone_width,
                                                      patch_probability=args.patch,
                                                      depth_error_probability=args.depth_errors)
        # With --reflectance-only autograd records the reflectance decoders alone (nothing
        # else requires a gradient), so the normal loss is only logged.
        refl, normal = model(x)
        loss, lr_loss, ln_loss = training_loss(refl, refl_t, normal, normal_t, args.normal_weight)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        step += 1
        sums["refl"] += float(lr_loss)
        sums["normal"] += float(ln_loss)
        sums["n"] += 1
        if step % 20 == 0:
            entry = {"step": step, "seconds": round(time.time() - start, 1), "lr": lr, "small": small,
                     "rooms": len(pool.rooms), "refl_loss": sums["refl"] / sums["n"],
                     "normal_loss": sums["normal"] / sums["n"]}
            log.write(json.dumps(entry) + "\n")
            log.flush()
            print(json.dumps(entry), flush=True)
            sums = {"refl": 0.0, "normal": 0.0, "n": 0}
        if time.time() - last_save > args.save_minutes * 60:
            save(ckpt, model, {"step": step, "seconds": time.time() - start, "rooms": len(pool.rooms)})
            last_save = time.time()
    save(ckpt, model, {"step": step, "seconds": time.time() - start, "rooms": len(pool.rooms)})
    print(json.dumps({"done": True, "step": step, "seconds": round(time.time() - start, 1),
                      "rooms": len(pool.rooms)}), flush=True)


if __name__ == "__main__":
    main()
