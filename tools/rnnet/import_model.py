#!/usr/bin/python3
"""Turns one of our float model files back into a training checkpoint (what train.py --resume
and export.py --checkpoint read), so a shipped model can be fine-tuned after its checkpoint is
gone (a new machine starts without /work/data).

  /usr/bin/python3 tools/rnnet/import_model.py --model models/rnnet-v9-float.rnm \
      --calib /work/data/synth-heldout --count 8 --out /work/data/v8.pt

The file holds every ConvBN with its BatchNorm folded in (export.py), so the split between the
convolution and the BatchNorm is gone. Each BatchNorm is rebuilt so that eval mode gives the
folded layer exactly: with --calib, from the per-channel mean m and deviation d of the
convolution's output over those rooms (running_mean = m, running_var = d^2 - eps, weight = d,
bias = m + folded bias), so that in training mode, where batch statistics replace the running
ones, the layer still computes about the same function; without --calib, as an identity
(mean 0, variance 1 - eps, weight 1), which is exact in eval mode only.
The import is checked: the model re-exported from the checkpoint must give the file's weights.
"""
import argparse
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import model_file  # noqa: E402
import rnnet_model  # noqa: E402


class _SourceTracer(rnnet_model.GraphEmitter):
    """The emitter, also noting for each conv node the module it came from: a ConvBN, a decoder's
    head convolution, or None for the fixed base selections."""

    def __init__(self):
        super().__init__()
        self.sources = []
        self._pending = None
        self._head = None  # inside a decoder, the conv no ConvBN claims is its head

    def conv(self, x, weight, bias, stride, relu):
        self.sources.append(self._pending if self._pending is not None else self._head)
        self._pending = None
        return super().conv(x, weight, bias, stride, relu)

    def convbn(self, x, m):
        self._pending = m
        return super().convbn(x, m)

    def decoder(self, features, m):
        self._head = m.head
        try:
            return super().decoder(features, m)
        finally:
            self._head = None


def conv_tensors(graph, blob):
    """(weight OHWI, bias) of every conv node of the file, in graph order."""
    out = []
    for node in graph["nodes"]:
        if node["op"] != "conv":
            continue
        pair = []
        for key in ("weight", "bias"):
            ref = node[key]
            if ref["dtype"] != "f32":
                raise ValueError(f"conv {node['out']}: {key} is {ref['dtype']}, not f32 "
                                 "(an int8 model cannot be imported; use the float one)")
            data = bytes(blob[ref["offset"]:ref["offset"] + ref["bytes"]])
            pair.append(torch.frombuffer(bytearray(data), dtype=torch.float32).reshape(ref["shape"]).clone())
        out.append(tuple(pair))
    return out


def load_folded(model, tensors, sources):
    """Weights into the model; returns {ConvBN: folded bias} for the BatchNorm rebuild."""
    if len(tensors) != len(sources):
        raise ValueError(f"the file has {len(tensors)} convolutions, its config builds {len(sources)}")
    biases = {}
    with torch.no_grad():
        for i, ((w, b), m) in enumerate(zip(tensors, sources)):
            if m is None:
                continue  # a fixed base selection: rebuilt from the config
            target = m.conv if isinstance(m, rnnet_model.ConvBN) else m
            shape = tuple(w.permute(0, 3, 1, 2).shape)
            if tuple(target.weight.shape) != shape:
                raise ValueError(f"convolution {i}: file shape {shape}, model {tuple(target.weight.shape)}")
            target.weight.copy_(w.permute(0, 3, 1, 2))
            if isinstance(m, rnnet_model.ConvBN):
                biases[m] = b
                bn = m.bn
                bn.running_mean.zero_()
                bn.running_var.fill_(1.0 - bn.eps)
                bn.weight.fill_(1.0)
                bn.bias.copy_(b)
            else:
                target.bias.copy_(b)
    return biases


def room_inputs(folders):
    """The network input of each rendered room (its colour and ground-truth depth)."""
    for folder in folders:
        rgb, depth = dataset.load_room(folder)[:2]
        yield dataset.make_input(rgb.unsqueeze(0), depth.unsqueeze(0))


def calibrate_on_inputs(model, biases, inputs):
    """Per-channel statistics of each ConvBN's convolution output over the inputs (eval mode, so
    every layer sees the exact folded network's activations)."""
    sums = {m: [0.0, 0.0, 0] for m in biases}
    hooks = []
    for m in biases:
        def hook(module, inputs, output, m=m):
            s = sums[m]
            s[0] = s[0] + output.double().sum((0, 2, 3))
            s[1] = s[1] + (output.double() ** 2).sum((0, 2, 3))
            s[2] += output.shape[0] * output.shape[2] * output.shape[3]
        hooks.append(m.conv.register_forward_hook(hook))
    model.eval()
    with torch.no_grad():
        for x in inputs:
            model(x)
    for h in hooks:
        h.remove()
    with torch.no_grad():
        for m, (s1, s2, n) in sums.items():
            mean = s1 / n
            var = s2 / n - mean ** 2
            bn = m.bn
            # Dead channels (variance ~0) keep the identity: any weight gives the same output.
            live = var > 1e-6
            var = torch.where(live, var, torch.ones_like(var)).float()
            mean = torch.where(live, mean, torch.zeros_like(mean)).float()
            deviation = torch.sqrt(var)
            bn.running_mean.copy_(mean)
            bn.running_var.copy_(var - bn.eps)
            bn.weight.copy_(deviation)
            bn.bias.copy_(mean + biases[m])


def check_reexport(model, tensors):
    """Largest relative difference between the file's convolutions and the re-exported ones."""
    model.eval()
    again = _SourceTracer()
    again.emit(model)
    mine = conv_tensors({"nodes": again.nodes}, again.blob)
    worst = 0.0
    for (w0, b0), (w1, b1) in zip(tensors, mine):
        for a, b in ((w0, w1), (b0, b1)):
            worst = max(worst, float((a - b).abs().max() / a.abs().max().clamp_min(1e-6)))
    return worst


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", required=True, help="float model file (.rnm)")
    p.add_argument("--out", required=True, help="checkpoint to write (.pt)")
    p.add_argument("--calib", nargs="*", default=[], help="room folders or folders of rooms (rig synth)")
    p.add_argument("--count", type=int, default=8, help="rooms used from --calib")
    args = p.parse_args()
    torch.set_grad_enabled(False)
    try:
        graph, blob = model_file.read_model(args.model)
    except (OSError, ValueError) as e:
        sys.exit(f"import_model: {e}")
    if "config" not in graph:
        sys.exit(f"import_model: {args.model} has no config")
    model = rnnet_model.RNNet(graph["config"])
    tracer = _SourceTracer()
    tracer.emit(model)
    try:
        tensors = conv_tensors(graph, blob)
        biases = load_folded(model, tensors, tracer.sources)
    except ValueError as e:
        sys.exit(f"import_model: {args.model}: {e}")
    folders = []
    for root in args.calib:
        folders += [root] if os.path.isfile(os.path.join(root, "top.png")) else dataset.complete_rooms(root)
    if args.calib and not folders:
        sys.exit(f"import_model: no rendered rooms in {' '.join(args.calib)}")
    if folders:
        calibrate_on_inputs(model, biases, room_inputs(folders[:args.count]))
    worst = check_reexport(model, tensors)
    if worst > 1e-4:
        sys.exit(f"import_model: the re-exported weights differ from the file's by {worst:.2e} (relative)")
    tmp = args.out + ".tmp"
    torch.save({"config": model.config, "state_dict": model.state_dict(), "imported_from": args.model,
                "calibration_rooms": folders[:args.count]}, tmp)
    os.replace(tmp, args.out)
    print(f"import_model: wrote {args.out} ({len(tensors)} convolutions, re-export within {worst:.1e}, "
          f"BatchNorm from {min(len(folders), args.count)} rooms)")


if __name__ == "__main__":
    main()
