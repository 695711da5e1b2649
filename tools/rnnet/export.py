#!/usr/bin/python3
"""Exports an RN-Net (trained checkpoint or random weights) to our model file and to ONNX.

  /usr/bin/python3 tools/rnnet/export.py --preset published --random 1 --out net.rnnet \
      --onnx net.onnx --onnx-size 512x1024

--config FILE takes a JSON config like rnnet_model.PUBLISHED_CONFIG, --config-from MODEL the
config stored in one of our model files (e.g. models/rnnet-v9-float.rnm: the shipped
architecture with random weights, for the benchmark); --checkpoint FILE a
torch.save()d dict {"config": ..., "state_dict": ...}. The ONNX graph has the Identity nodes
that PyTorch 1.13 emits for shared initializers removed (OpenCV 4.6's importer rejects them).
"""
import argparse
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import model_file  # noqa: E402
import rnnet_model  # noqa: E402

PRESETS = {
    "published": rnnet_model.PUBLISHED_CONFIG,
    # The narrower net we ship (2-core training budget): half-width quarter net, one block per
    # encoder stage in the full-size net.
    "shipped": {
        "full": {"widths": [8, 16, 32, 64, 128], "out": 8, "blocks": [1, 1, 1, 1]},
        "quarter": {"widths": [32, 32, 64, 128, 256], "out": 16, "blocks": [2, 2, 2, 2]},
        "input_scale": [1.0, 1.0, 1.0, 0.25],
        "input_shift": [0.0, 0.0, 0.0, -1.0],
    },
    # Tiny widths for the golden test.
    "tiny": {
        "full": {"widths": [4, 4, 8, 8, 8], "out": 4, "blocks": [1, 1, 1, 1]},
        "quarter": {"widths": [4, 8, 8, 8, 16], "out": 4, "blocks": [1, 1, 1, 1]},
        "input_scale": [1.0, 1.0, 1.0, 0.25],
        "input_shift": [0.0, 0.0, 0.0, -1.0],
    },
}


def randomize(model, seed):
    """Random weights with non-trivial BatchNorm statistics, so BN folding is exercised.
    Scaled so activations neither vanish nor explode through the residual stacks."""
    g = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, torch.nn.Conv2d):
                fan_in = m.in_channels * m.kernel_size[0] * m.kernel_size[1]
                m.weight.copy_(torch.randn(m.weight.shape, generator=g) * (1.0 / fan_in) ** 0.5)
                if m.bias is not None:
                    m.bias.copy_(torch.randn(m.bias.shape, generator=g) * 0.1)
            elif isinstance(m, torch.nn.BatchNorm2d):
                n = m.num_features
                m.weight.copy_(0.5 + 0.5 * torch.rand(n, generator=g))
                m.bias.copy_(0.1 * torch.randn(n, generator=g))
                m.running_mean.copy_(0.1 * torch.randn(n, generator=g))
                m.running_var.copy_(0.5 + torch.rand(n, generator=g))


def build(args):
    if args.checkpoint:
        ckpt = torch.load(args.checkpoint, map_location="cpu")
        model = rnnet_model.RNNet(ckpt["config"])
        model.load_state_dict(ckpt["state_dict"])
    else:
        if args.config_from:
            config = model_file.read_model(args.config_from)[0]["config"]
        elif args.config:
            config = json.load(open(args.config))
        else:
            config = PRESETS[args.preset]
        model = rnnet_model.RNNet(config)
        randomize(model, args.random)
    model.eval()
    return model


def export_model_file(model, path):
    emitter = rnnet_model.GraphEmitter()
    graph = emitter.emit(model)
    graph["config"] = model.config
    model_file.write_model(path, graph, emitter.blob)


def strip_identity_nodes(onnx_model):
    """Rewire each Identity's consumers to its input and drop it (OpenCV 4.6 workaround)."""
    graph = onnx_model.graph
    rename = {n.output[0]: n.input[0] for n in graph.node if n.op_type == "Identity"}

    def resolve(name):
        while name in rename:
            name = rename[name]
        return name

    keep = [n for n in graph.node if n.op_type != "Identity"]
    for n in keep:
        for i, name in enumerate(n.input):
            n.input[i] = resolve(name)
    for o in graph.output:
        if o.name in rename:
            raise RuntimeError(f"graph output {o.name} is an Identity; cannot strip it")
    del graph.node[:]
    graph.node.extend(keep)


class RawOutputs(torch.nn.Module):
    """The ONNX graph: network through sigmoid and normalisation (the camera-facing flip needs a
    per-pixel direction constant and is cheap; it stays in our runtime's post-processing)."""

    def __init__(self, model):
        super().__init__()
        self.model = model

    def forward(self, x):
        reflectance, n = self.model.outputs(x)
        # sqrt(|n|^2 + eps^2) instead of clamp(|n|, eps): OpenCV 4.6 cannot import opset-11 Clip.
        norm = torch.sqrt((n * n).sum(dim=1, keepdim=True) + rnnet_model.NORMAL_EPS ** 2)
        return reflectance, n / norm


def export_onnx(model, path, h, w):
    import onnx
    x = torch.zeros(1, model.input_scale.shape[1], h, w)
    tmp = path + ".tmp"
    torch.onnx.export(RawOutputs(model), x, tmp, opset_version=11, input_names=["input"],
                      output_names=["reflectance", "normal"], do_constant_folding=True)
    m = onnx.load(tmp)
    strip_identity_nodes(m)
    onnx.save(m, tmp)
    os.replace(tmp, path)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--preset", choices=sorted(PRESETS), default="shipped")
    p.add_argument("--config")
    p.add_argument("--config-from", help="use the config stored in this model file")
    p.add_argument("--checkpoint")
    p.add_argument("--random", type=int, default=1, help="seed for random weights")
    p.add_argument("--out", required=True, help="our model file (.rnnet)")
    p.add_argument("--onnx", help="also write ONNX here")
    p.add_argument("--onnx-size", default="512x1024", help="HxW of the ONNX input")
    p.add_argument("--onnx-zero-pad", help="also write an ONNX with zero instead of wrap-around "
                   "padding in width (same MACs; OpenCV's best case, for the benchmark)")
    p.add_argument("--summary", action="store_true", help="print params and MACs at 512x1024")
    args = p.parse_args()
    torch.set_grad_enabled(False)
    model = build(args)
    export_model_file(model, args.out)
    if args.onnx:
        h, w = (int(v) for v in args.onnx_size.split("x"))
        export_onnx(model, args.onnx, h, w)
    if args.onnx_zero_pad:
        h, w = (int(v) for v in args.onnx_size.split("x"))
        rnnet_model.ZERO_PAD_WIDTH = True
        export_onnx(model, args.onnx_zero_pad, h, w)
        rnnet_model.ZERO_PAD_WIDTH = False
    if args.summary:
        print(json.dumps({"params": rnnet_model.count_params(model),
                          "macs_512x1024": rnnet_model.count_macs(model, 512, 1024)}))


if __name__ == "__main__":
    main()
