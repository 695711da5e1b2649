#!/usr/bin/env python3
"""How much a model's reflectance depends on the tone curve of its input.

usage: evaluate_tone.py MODEL.rnm WORK_DIR ROOM...   (rooms rendered by render_dataset.sh, with top.exr)

Each room's linear render (top.exr times its exposure) is encoded twice, with the sRGB curve
(clipped at 1, what `rig synth` writes) and with dataset.filmic_tone's defaults (a filmic
S-curve like lrg360's bedroom), reduced to 256x512, and run through `rig rnnet --mirror` with
the room's ground-truth depth. Prints the mean reflectance sMSE (full frame, one least-squares
scale, as `rig eval`) of each encoding over the rooms. Needs the build's rig binary (RIG, default
build/tools/rig/rig)."""
import json
import os
import subprocess
import sys

os.environ["OPENCV_IO_ENABLE_OPENEXR"] = "1"
import cv2  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RIG = os.environ.get("RIG", os.path.join(HERE, "..", "..", "build", "tools", "rig", "rig"))
SIZE = (512, 256)  # the nets' training size (width, height)


def srgb_encode(linear):
    x = np.clip(linear, 0, 1)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)


def smse(pred, truth):
    scale = (pred * truth).sum() / (pred * pred).sum()
    return float(((scale * pred - truth) ** 2).mean())


def read_png_unit(path):
    return cv2.imread(path)[:, :, ::-1].astype(np.float64) / 255


def room_scores(model, work, room):
    """{encoding: sMSE} of one room."""
    name = os.path.basename(room.rstrip("/"))
    linear = cv2.resize(dataset.read_radiance(room).permute(1, 2, 0).numpy(), SIZE, interpolation=cv2.INTER_AREA)
    depth = cv2.imread(os.path.join(room, "depth.exr"), cv2.IMREAD_UNCHANGED)
    depth = depth if depth.ndim == 2 else depth[:, :, 0]
    depth_path = os.path.join(work, name + "-depth.exr")
    cv2.imwrite(depth_path, cv2.resize(depth, SIZE, interpolation=cv2.INTER_NEAREST).astype(np.float32))
    truth = cv2.resize(read_png_unit(os.path.join(room, "reflectance.png")), SIZE, interpolation=cv2.INTER_AREA)
    encodings = {"srgb": srgb_encode(linear), "filmic": dataset.filmic_tone(torch.from_numpy(linear)).numpy()}
    scores = {}
    for tone, encoded in encodings.items():
        png = os.path.join(work, "%s-%s.png" % (name, tone))
        cv2.imwrite(png, np.round(encoded[:, :, ::-1] * 255).astype(np.uint8))
        out = os.path.join(work, "%s-%s" % (name, tone))
        subprocess.run([RIG, "rnnet", "--top", png, "--depth", depth_path, "--model", model, "--mirror",
                        "--out", out], check=True, stdout=subprocess.DEVNULL)
        scores[tone] = smse(read_png_unit(os.path.join(out, "reflectance.png")), truth)
    return scores


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    model, work, rooms = sys.argv[1], sys.argv[2], sys.argv[3:]
    os.makedirs(work, exist_ok=True)
    per_room = [room_scores(model, work, room) for room in rooms]
    means = {tone: round(float(np.mean([r[tone] for r in per_room])), 5) for tone in ("srgb", "filmic")}
    print(json.dumps({"rooms": len(rooms), "smse_full": means, "model": model}))


if __name__ == "__main__":
    main()
