#!/usr/bin/env python3
"""Fits the gloss corrector of `rig process` (pipeline/refine/gloss_correction.h) and writes
its weights as C++ (pipeline/refine/gloss_corrector_weights.h), or a golden case for the C++
port's test.

RN-Net sees one camera. A glossy surface looks different from the bottom camera 20 cm lower
(its reflection moves), paint does not, so the two views' disagreement says where the net's
reflectance holds light that is not paint. The corrector is a per-pixel MLP (8-16-16-1, tanh)
on features of that disagreement, of our depth's edges (where warp errors mimic it), of the
image's texture and of the image's and the reflectance's log luminance; its output, clamped to
[-1.5, 0.5], is the log of a factor on the refined reflectance (sRGB), divided by the factor's
median over the image so that the reflectance stays within [0, 1]. It is fitted to lower the
reflectance sMSE (one scale per room, as `rig eval`) over rig synth rooms that no choice was
made on.

usage:
  fit_gloss_corrector.py fit ROOMS_ROOT RUNS_ROOT OUT.pt      rooms: ROOT/<set>/seed*/ with
      top.png, bottom.png, reflectance.png, scene.json; runs: `rig process` outputs in
      RUNS_ROOT/<set>/<seed>/ (tools/rnnet/evaluate_process.sh writes them)
  fit_gloss_corrector.py export WEIGHTS.pt HEADER.h
  fit_gloss_corrector.py eval WEIGHTS.pt ROOMS_ROOT RUNS_ROOT  mean sMSE ratio per set
  fit_gloss_corrector.py golden WEIGHTS.pt ROOM RUN OUT_DIR    a 64x128 case for the C++ test

The shipped weights (session 24): fitted on 24 rooms at 512x1024, 4 of each held-out style
(render_training_sets.sh, the gloss-fit-* sets), 400 Adam steps at 1e-2 on 30000 pixels per
room. That run was not seeded; `fit` seeds torch and numpy, so a re-fit gives a close but not
identical corrector.
"""
import glob
import json
import os
import sys

os.environ["OPENCV_IO_ENABLE_OPENEXR"] = "1"
import cv2  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

FEATURES = 8
HIDDEN = 16
CLAMP = (-1.5, 0.5)


def srgb_to_linear(a):
    return np.where(a <= 0.04045, a / 12.92, ((a + 0.055) / 1.055) ** 2.4).astype(np.float32)


def scales(height):
    """Pixel scales of the features, fixed at 512 rows and scaled with the image."""
    s = height / 512.0
    return {"blur": 2.0 * s, "wide": 8.0 * s, "window": 2 * max(1, round(4 * s)) + 1,
            "search": max(1, round(s))}


def bottom_warped(bottom, depth, baseline):
    """The bottom image seen from the top camera through our depth (bilinear, seam wrapped)."""
    h, w = depth.shape
    u = np.arange(w) + 0.5
    v = np.arange(h) + 0.5
    lam, phi = np.meshgrid(2 * np.pi * u / w - np.pi, np.pi * v / h - np.pi / 2)
    d = np.stack([np.cos(phi) * np.sin(lam), np.sin(phi), np.cos(phi) * np.cos(lam)], -1)
    p = depth[..., None] * d - np.array([0, baseline, 0.0])
    q = p / np.linalg.norm(p, axis=2)[..., None]
    mapx = ((np.arctan2(q[..., 0], q[..., 2]) + np.pi) / (2 * np.pi) * w - 0.5).astype(np.float32)
    mapy = ((np.arcsin(np.clip(q[..., 1], -1, 1)) + np.pi / 2) / np.pi * h - 0.5).astype(np.float32)
    pad = 2
    return cv2.remap(pad_for_remap(bottom, pad), mapx + pad, mapy + pad, cv2.INTER_LINEAR,
                     borderMode=cv2.BORDER_REPLICATE)


def pad_for_remap(image, pad):
    """pipeline/core/rotate.h's padForRemap: columns wrap; beyond a pole, row -1-k at longitude
    lon is row k at lon + 180 degrees."""
    h, w = image.shape[:2]
    body = np.concatenate([image[:, w - pad:], image, image[:, :pad]], 1)
    turn = (np.arange(w + 2 * pad) - pad + w // 2) % w + pad
    top = [body[k][turn] for k in range(pad)][::-1]
    bottom = [body[h - 1 - k][turn] for k in range(pad)]
    return np.concatenate([np.stack(top), body, np.stack(bottom)], 0)


def blur(a, sigma):
    return cv2.GaussianBlur(a, (0, 0), sigma)


def shifted(a, dv, du):
    """a moved by (dv, du) pixels: columns wrap at the seam, rows repeat at the poles."""
    out = np.roll(a, du, 1)
    if dv > 0:
        out = np.concatenate([np.repeat(out[:1], dv, 0), out[:-dv]], 0)
    elif dv < 0:
        out = np.concatenate([out[-dv:], np.repeat(out[-1:], -dv, 0)], 0)
    return out


def features(top_linear, bottom_linear, depth, reflectance_srgb, baseline):
    """(H, W, 8) float32, in the order the C++ port computes them."""
    h, w = depth.shape
    k = scales(h)
    lt = top_linear.mean(2)
    lb = bottom_warped(bottom_linear, depth, baseline).mean(2)
    bt = blur(lt, k["blur"])
    bb = blur(lb, k["blur"])
    below = np.maximum(bt, 1e-4)
    rel0 = np.abs(bt - bb) / below
    rel1 = np.full(bt.shape, np.inf, np.float32)
    r = k["search"]
    for dv in range(-r, r + 1):
        for du in range(-r, r + 1):
            rel1 = np.minimum(rel1, np.abs(bt - shifted(bb, dv, du)) / below)
    ld = np.log(np.maximum(depth, 0.05)).astype(np.float32)
    kernel = np.ones((k["window"], k["window"]), np.uint8)
    edge = cv2.dilate(ld, kernel) - cv2.erode(ld, kernel)
    ll = np.log(lt + 1e-3).astype(np.float32)
    tex = np.sqrt(np.maximum(blur(ll * ll, k["blur"]) - blur(ll, k["blur"]) ** 2, 0))
    lr = np.log(reflectance_srgb.mean(2) + 0.01).astype(np.float32)
    f = np.stack([np.minimum(rel0, 2), np.minimum(rel1, 2), np.minimum(blur(rel0, k["wide"]), 2),
                  np.minimum(blur(rel1, k["wide"]), 2), np.minimum(edge, 3), tex,
                  ll - np.median(ll), lr - np.median(lr)], -1)
    return f.astype(np.float32)


class Corrector(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.m = torch.nn.Sequential(torch.nn.Linear(FEATURES, HIDDEN), torch.nn.Tanh(),
                                     torch.nn.Linear(HIDDEN, HIDDEN), torch.nn.Tanh(),
                                     torch.nn.Linear(HIDDEN, 1))
        torch.nn.init.zeros_(self.m[4].weight)  # starts as the identity (factor 1)
        torch.nn.init.zeros_(self.m[4].bias)

    def forward(self, x):
        return torch.clamp(self.m(x)[..., 0], *CLAMP)


def load_room(room, run):
    top = srgb_to_linear(cv2.imread(os.path.join(room, "top.png"))[..., ::-1] / 255.0)
    bottom = srgb_to_linear(cv2.imread(os.path.join(room, "bottom.png"))[..., ::-1] / 255.0)
    depth = cv2.imread(os.path.join(run, "depth.exr"), cv2.IMREAD_UNCHANGED)
    depth = depth[..., 0] if depth.ndim == 3 else depth
    refl = cv2.imread(os.path.join(run, "reflectance_refined.png"))[..., ::-1] / 255.0
    baseline = 0.2
    scene = os.path.join(room, "scene.json")
    if os.path.exists(scene):
        baseline = json.load(open(scene)).get("baseline", 0.2)
    return top, bottom, depth.astype(np.float32), refl.astype(np.float32), baseline


def rooms(root, runs):
    for set_dir in sorted(glob.glob(os.path.join(root, "*/"))):
        name = os.path.basename(set_dir.rstrip("/"))
        for room in sorted(glob.glob(os.path.join(set_dir, "seed*"))):
            run = os.path.join(runs, name, os.path.basename(room))
            if os.path.exists(os.path.join(run, "reflectance_refined.png")):
                yield name, room, run


def smse(p, g):
    s = (p * g).sum() / (p * p).sum()
    return ((s * p - g) ** 2).mean()


def fit(root, runs, out):
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    data = []
    for _, room, run in rooms(root, runs):
        top, bottom, depth, refl, baseline = load_room(room, run)
        f = features(top, bottom, depth, refl, baseline)
        truth = cv2.imread(os.path.join(room, "reflectance.png"))[..., ::-1] / 255.0
        pick = rng.choice(f.shape[0] * f.shape[1], 30000, replace=False)
        data.append((torch.tensor(f.reshape(-1, FEATURES)[pick]),
                     torch.tensor(refl.reshape(-1, 3)[pick]),
                     torch.tensor(truth.reshape(-1, 3)[pick], dtype=torch.float32)))
    if not data:
        sys.exit("fit_gloss_corrector: no rooms with runs under %s and %s" % (root, runs))
    net = Corrector()
    opt = torch.optim.Adam(net.parameters(), 1e-2)
    base = [smse(r, g).item() for _, r, g in data]
    for step in range(400):
        opt.zero_grad()
        loss = sum(smse(r * torch.exp(net(f))[:, None], g) / b for (f, r, g), b in zip(data, base))
        loss = loss / len(data)
        loss.backward()
        opt.step()
        if step % 100 == 0 or step == 399:
            print("step %d: mean sMSE ratio %.4f" % (step, loss.item()), flush=True)
    torch.save(net.state_dict(), out)


def corrector(weights):
    net = Corrector()
    net.load_state_dict(torch.load(weights))
    return net


def factor(net, f):
    """The factor map, divided by its median: the fit is blind to a global scale (sMSE is), and
    the reflectance must stay within [0, 1], so the typical pixel keeps its value."""
    with torch.no_grad():
        k = np.exp(net(torch.tensor(f)).numpy())
    return k / np.median(k)


def evaluate(weights, root, runs):
    net = corrector(weights)
    per_set = {}
    for name, room, run in rooms(root, runs):
        top, bottom, depth, refl, baseline = load_room(room, run)
        k = factor(net, features(top, bottom, depth, refl, baseline))
        truth = cv2.imread(os.path.join(room, "reflectance.png"))[..., ::-1] / 255.0
        per_set.setdefault(name, []).append((smse(refl, truth),
                                             smse(np.minimum(refl * k[..., None], 1), truth)))
    ratios = []
    for name, pairs in per_set.items():
        before = np.mean([p[0] for p in pairs])
        after = np.mean([p[1] for p in pairs])
        ratios.append(after / before)
        print("%s: %.5f -> %.5f (%.4f)" % (name, before, after, after / before))
    print("mean ratio %.4f over %d sets" % (np.mean(ratios), len(ratios)))


def export(weights, header):
    state = corrector(weights).state_dict()

    def array(name, t):
        values = ", ".join("%.9gf" % v for v in t.flatten().tolist())
        return "inline constexpr float %s[%d] = {%s};\n" % (name, t.numel(), values)

    text = ("// Generated by tools/shading/fit_gloss_corrector.py export: do not edit.\n"
            "// The gloss corrector's MLP (pipeline/refine/gloss_correction.h): row-major weights\n"
            "// [out][in] and biases of its three layers.\n#pragma once\n\n"
            "namespace rig::refine::gloss_weights {\n\n"
            "// The checkpoint these came from, recorded in rig process's manifest.\n"
            "inline constexpr const char* kSource = \"%s\";\n\n" % os.path.basename(weights))
    for i, layer in ((0, "First"), (2, "Second"), (4, "Third")):
        text += array("k%sWeight" % layer, state["m.%d.weight" % i])
        text += array("k%sBias" % layer, state["m.%d.bias" % i])
    text += "\n}  // namespace rig::refine::gloss_weights\n"
    with open(header + ".partial", "w") as out:
        out.write(text)
    os.replace(header + ".partial", header)


def golden(weights, room, run, out_dir):
    """One room reduced to 64x128, its inputs (half floats, the features computed from those
    rounded values) and the expected factor."""
    top, bottom, depth, refl, baseline = load_room(room, run)
    size = (128, 64)
    small = lambda a: cv2.resize(a, size, interpolation=cv2.INTER_AREA)
    half = lambda a: a.astype(np.float16).astype(np.float32)
    top, bottom, refl = half(small(top)), half(small(bottom)), half(small(refl))
    depth = half(cv2.resize(depth, size, interpolation=cv2.INTER_NEAREST))
    k = factor(corrector(weights), features(top, bottom, depth, refl, baseline))
    os.makedirs(out_dir, exist_ok=True)
    as_half = [cv2.IMWRITE_EXR_TYPE, cv2.IMWRITE_EXR_TYPE_HALF]
    for name, image in (("top_linear", top), ("bottom_linear", bottom), ("reflectance_srgb", refl)):
        cv2.imwrite(os.path.join(out_dir, name + ".exr"), image[..., ::-1], as_half)
    cv2.imwrite(os.path.join(out_dir, "depth.exr"), depth, as_half)
    cv2.imwrite(os.path.join(out_dir, "factor.exr"), k.astype(np.float32))
    json.dump({"baseline": baseline, "source": os.path.basename(room)},
              open(os.path.join(out_dir, "golden.json"), "w"))


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in ("fit", "export", "eval", "golden"):
        sys.exit(__doc__)
    command, args = sys.argv[1], sys.argv[2:]
    wanted = {"fit": 3, "export": 2, "eval": 3, "golden": 4}[command]
    if len(args) != wanted:
        sys.exit(__doc__)
    {"fit": fit, "export": export, "eval": evaluate, "golden": golden}[command](*args)


if __name__ == "__main__":
    main()
