"""RN-Net in PyTorch: the pyramid of two residual U-Nets that pipeline/rnnet runs in C++.

The graph is mirrored node for node by emit_graph(), which writes the JSON graph of our model
file; the golden test (tests/rnnet) checks that the C++ float path reproduces forward().
Conventions shared with the C++ runtime (pipeline/rnnet/README.md):
- convolutions and the max-pool wrap around in width (the +-180 degree seam of the panorama)
  and pad with zeros (max-pool: -inf) in height;
- bilinear up-sampling is F.interpolate(..., align_corners=False) (PyTorch's half-pixel rule,
  source coordinates below 0 clamped to 0, the last row/column replicated);
- outputs: reflectance = sigmoid(up4(R_quarter) + R_full); normal = the unit vector of
  up4(N_quarter) + N_full, flipped where needed to face the camera (n . d <= 0 for the viewing
  direction d of the pixel, DESIGN.md conventions).
"""
import math

import torch
import torch.nn as nn
import torch.nn.functional as F

PUBLISHED_CONFIG = {
    "full": {"widths": [8, 16, 32, 64, 128], "out": 8, "blocks": [2, 2, 2, 2]},
    "quarter": {"widths": [64, 64, 128, 256, 512], "out": 32, "blocks": [2, 2, 2, 2]},
    # Input normalisation applied before both nets: x * scale + shift per channel (R, G, B, depth).
    "input_scale": [1.0, 1.0, 1.0, 0.25],
    "input_shift": [0.0, 0.0, 0.0, -1.0],
}

NORMAL_EPS = 1e-6

# Benchmark-only switch: ordinary zero padding in width instead of the wrap-around (same
# MACs), to time OpenCV DNN on its best case without the Slice/Concat nodes of circular pads.
ZERO_PAD_WIDTH = False


def wrap_pad_width(x, pad):
    if pad == 0:
        return x
    return F.pad(x, (pad, pad, 0, 0)) if ZERO_PAD_WIDTH else F.pad(x, (pad, pad, 0, 0), mode="circular")


def conv_wrapped(conv, x, pad):
    """conv (built with padding (pad, 0)) applied with the width padding of wrap_pad_width."""
    if ZERO_PAD_WIDTH:
        return F.conv2d(x, conv.weight, conv.bias, conv.stride, padding=(pad, pad))
    return conv(wrap_pad_width(x, pad))


class ConvBN(nn.Module):
    """k x k convolution (wrapping in width) + BatchNorm, optional ReLU."""

    def __init__(self, cin, cout, k, stride, relu):
        super().__init__()
        self.pad = k // 2
        self.conv = nn.Conv2d(cin, cout, k, stride=stride, padding=(self.pad, 0), bias=False)
        self.bn = nn.BatchNorm2d(cout)
        self.relu = relu

    def forward(self, x):
        y = self.bn(conv_wrapped(self.conv, x, self.pad))
        return F.relu(y) if self.relu else y


class BasicBlock(nn.Module):
    """Two 3x3 conv+BN (ReLU between), identity or 1x1 projection shortcut, ReLU after the sum."""

    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1 = ConvBN(cin, cout, 3, stride, relu=True)
        self.conv2 = ConvBN(cout, cout, 3, 1, relu=False)
        self.shortcut = ConvBN(cin, cout, 1, stride, relu=False) if stride != 1 or cin != cout else None

    def forward(self, x):
        s = x if self.shortcut is None else self.shortcut(x)
        return F.relu(self.conv2(self.conv1(x)) + s)


def up2(x):
    return F.interpolate(x, scale_factor=2, mode="bilinear", align_corners=False)


class Decoder(nn.Module):
    """From the deepest encoder level up to the input size: per level, up x2, a BasicBlock to
    the skip's width, plus the long skip; then up x2, a block to `out` and a 3x3 conv to 3."""

    def __init__(self, widths, out):
        super().__init__()
        levels = list(reversed(widths[:-1]))  # skip widths from deep to shallow
        cin = widths[-1]
        self.blocks = nn.ModuleList()
        for c in levels:
            self.blocks.append(BasicBlock(cin, c, 1))
            cin = c
        self.final = BasicBlock(cin, out, 1)
        self.head = nn.Conv2d(out, 3, 3, padding=(1, 0), bias=True)

    def forward(self, features):
        d = features[-1]
        for block, skip in zip(self.blocks, reversed(features[:-1])):
            d = block(up2(d)) + skip
        d = self.final(up2(d))
        return conv_wrapped(self.head, d, 1)


class UNet(nn.Module):
    def __init__(self, cfg, cin=4, reflectance_members=1):
        super().__init__()
        w = cfg["widths"]
        self.stem = ConvBN(cin, w[0], 7, 2, relu=True)
        self.stages = nn.ModuleList()
        c = w[0]
        for i, (width, nblocks) in enumerate(zip(w[1:], cfg["blocks"])):
            blocks = []
            for b in range(nblocks):
                stride = 2 if (i > 0 and b == 0) else 1
                blocks.append(BasicBlock(c, width, stride))
                c = width
            self.stages.append(nn.Sequential(*blocks))
        self.reflectance = Decoder(w, cfg["out"])
        # An ensemble's further reflectance decoders on the same encoder (merge_reflectance.py).
        self.reflectance_more = nn.ModuleList(Decoder(w, cfg["out"]) for _ in range(reflectance_members - 1))
        self.normal = Decoder(w, cfg["out"])

    def forward(self, x):
        """([pre-activation reflectance of every member], pre-activation normal)."""
        s = self.stem(x)
        features = [s]
        if ZERO_PAD_WIDTH:
            y = F.max_pool2d(s, 3, stride=2, padding=1)
        else:
            y = F.max_pool2d(wrap_pad_width(s, 1), 3, stride=2, padding=(1, 0))
        for stage in self.stages:
            y = stage(y)
            features.append(y)
        decoders = [self.reflectance, *self.reflectance_more]
        return [d(features) for d in decoders], self.normal(features)


def viewing_directions(h, w, device=None):
    """(3, h, w) unit viewing directions of the equirect pixels (DESIGN.md conventions)."""
    u = (torch.arange(w, dtype=torch.float64) + 0.5) * (2 * math.pi / w) - math.pi
    v = (torch.arange(h, dtype=torch.float64) + 0.5) * (math.pi / h) - math.pi / 2
    lam = u.view(1, w).expand(h, w)
    phi = v.view(h, 1).expand(h, w)
    d = torch.stack([torch.cos(phi) * torch.sin(lam), torch.sin(phi), torch.cos(phi) * torch.cos(lam)])
    return d.float().to(device)


def input_channels(x, channels):
    """x[:, channels]; as a slice when they are consecutive, which ONNX exports as Slice (OpenCV
    4.6 imports Gather only with a single index)."""
    if list(channels) == list(range(channels[0], channels[0] + len(channels))):
        return x[:, channels[0]:channels[0] + len(channels)]
    return x[:, channels]


class RNNet(nn.Module):
    def __init__(self, config=PUBLISHED_CONFIG):
        super().__init__()
        self.config = config
        cin = config.get("input_channels", 4)
        # An ensemble of reflectance decoders on one encoder: forward() averages their
        # reflectances (after the sigmoid); tools/rnnet/merge_reflectance.py builds it.
        members = config.get("reflectance_members", 1)
        self.full = UNet(config["full"], cin, members)
        self.quarter = UNet(config["quarter"], cin, members)
        self.register_buffer("input_scale", torch.tensor(config["input_scale"]).view(1, cin, 1, 1))
        self.register_buffer("input_shift", torch.tensor(config["input_shift"]).view(1, cin, 1, 1))
        # Optional {"channels": [c0, c1, c2], "gain": g}: g * those raw input channels (a normal
        # estimate from the depth, tools/rnnet/geometry.py) are added to the normal before it
        # is normalised, so the nets learn a correction of the geometric normal.
        self.normal_base = config.get("normal_base")
        # Optional {"channels": [c0, c1, c2], "gain": g, "offset": o}: g * those input channels
        # + o are added to the reflectance before the sigmoid (a start from the colour image).
        self.reflectance_base = config.get("reflectance_base")

    def raw_members(self, x):
        """Pre-activation ([reflectance of every member], normal), each (n, 3, h, w)."""
        raw_input = x
        x = x * self.input_scale + self.input_shift
        r1, n1 = self.full(x)
        rq, nq = self.quarter(F.avg_pool2d(x, 4))
        up4 = lambda t: F.interpolate(t, scale_factor=4, mode="bilinear", align_corners=False)
        n = up4(nq) + n1
        if self.normal_base:
            n = n + self.normal_base["gain"] * input_channels(raw_input, self.normal_base["channels"])
        members = []
        for full, quarter in zip(r1, rq):
            r = up4(quarter) + full
            if self.reflectance_base:
                b = self.reflectance_base
                r = r + b["gain"] * input_channels(raw_input, b["channels"]) + b["offset"]
            members.append(r)
        return members, n

    def outputs(self, x):
        """(reflectance: the members' mean after the sigmoid, pre-normalisation normal)."""
        members, n = self.raw_members(x)
        return sum(torch.sigmoid(r) for r in members) / len(members), n

    def forward(self, x):
        reflectance, n = self.outputs(x)
        n = n / torch.clamp(torch.linalg.norm(n, dim=1, keepdim=True), min=NORMAL_EPS)
        d = viewing_directions(x.shape[2], x.shape[3], x.device)
        facing = torch.where((n * d).sum(dim=1, keepdim=True) > 0, -1.0, 1.0)
        return reflectance, n * facing


def fold_bn(convbn):
    """(weight OHWI float32 numpy, bias) of a ConvBN with its BatchNorm folded in (eval mode)."""
    bn = convbn.bn
    scale = bn.weight.detach() / torch.sqrt(bn.running_var + bn.eps)
    w = convbn.conv.weight.detach() * scale.view(-1, 1, 1, 1)
    b = bn.bias.detach() - bn.running_mean * scale
    return w.permute(0, 2, 3, 1).contiguous(), b


class GraphEmitter:
    """Writes the JSON graph and weight blob of our model file, node for node as forward()."""

    def __init__(self):
        self.nodes = []
        self.blob = bytearray()
        self.next_value = 1  # value 0 is the input

    def tensor(self, t, dtype="f32"):
        data = t.detach().float().contiguous().numpy().astype("<f4").tobytes()
        ref = {"dtype": dtype, "shape": list(t.shape), "offset": len(self.blob), "bytes": len(data)}
        self.blob += data
        return ref

    def node(self, op, inputs, **params):
        out = self.next_value
        self.next_value += 1
        self.nodes.append({"op": op, "in": inputs, "out": out, **params})
        return out

    def conv(self, x, weight, bias, stride, relu):
        cout, k, _, cin = weight.shape
        return self.node("conv", [x], k=k, stride=stride, pad=k // 2, cin=cin, cout=cout,
                         relu=relu, weight=self.tensor(weight), bias=self.tensor(bias))

    def convbn(self, x, m):
        w, b = fold_bn(m)
        return self.conv(x, w, b, m.conv.stride[0], m.relu)

    def block(self, x, m):
        s = x if m.shortcut is None else self.convbn(x, m.shortcut)
        y = self.convbn(self.convbn(x, m.conv1), m.conv2)
        return self.node("add", [y, s], relu=True)

    def decoder(self, features, m):
        d = features[-1]
        for block, skip in zip(m.blocks, reversed(features[:-1])):
            d = self.node("add", [self.block(self.node("upsample", [d], factor=2), block), skip], relu=False)
        d = self.block(self.node("upsample", [d], factor=2), m.final)
        w = m.head.weight.detach().permute(0, 2, 3, 1).contiguous()
        return self.conv(d, w, m.head.bias.detach(), 1, False)

    def unet(self, x, m, name):
        first = len(self.nodes)
        s = self.convbn(x, m.stem)
        features = [s]
        y = self.node("maxpool", [s], k=3, stride=2, pad=1)
        for stage in m.stages:
            for block in stage:
                y = self.block(y, block)
            features.append(y)
        r = [self.decoder(features, d) for d in (m.reflectance, *m.reflectance_more)]
        n = self.decoder(features, m.normal)
        for node in self.nodes[first:]:
            node["net"] = name
        return r, n

    def emit(self, model):
        x = self.node("input_norm", [0], scale=model.input_scale.flatten().tolist(),
                      shift=model.input_shift.flatten().tolist())
        r1, n1 = self.unet(x, model.full, "full")
        q = self.node("avgpool", [x], k=4)
        rq, nq = self.unet(q, model.quarter, "quarter")
        members = [self.node("add", [self.node("upsample", [quarter], factor=4), full], relu=False)
                   for full, quarter in zip(r1, rq)]
        n = self.node("add", [self.node("upsample", [nq], factor=4), n1], relu=False)
        cin = model.input_scale.shape[1]

        def base(spec):
            # A fixed 1x1 float convolution outside both nets selects the base channels.
            select = torch.zeros(3, 1, 1, cin)
            for o, c in enumerate(spec["channels"]):
                select[o, 0, 0, c] = spec["gain"]
            return self.conv(0, select, torch.full((3,), float(spec.get("offset", 0.0))), 1, False)

        if model.normal_base:
            n = self.node("add", [n, base(model.normal_base)], relu=False)
        if model.reflectance_base:
            reflectance_base = base(model.reflectance_base)
            members = [self.node("add", [r, reflectance_base], relu=False) for r in members]
        members = [self.node("sigmoid", [r]) for r in members]
        r = members[0]
        for other in members[1:]:
            r = self.node("add", [r, other], relu=False)
        if len(members) > 1:
            # The mean: a fixed 1x1 float convolution by 1 / members (outside both nets, so the
            # quantizer leaves it and the sum before it in float).
            r = self.conv(r, torch.eye(3).view(3, 1, 1, 3) / len(members), torch.zeros(3), 1, False)
        n = self.node("normalize_facing", [n], eps=NORMAL_EPS)
        return {"values": self.next_value, "input": 0, "input_channels": cin,
                "outputs": {"reflectance": r, "normal": n}, "nodes": self.nodes}


def count_params(model):
    return sum(p.numel() for p in model.parameters())


def count_macs(model, h, w):
    """Multiply-accumulates of all convolutions for one h x w input (hooks on Conv2d)."""
    total = [0]

    def hook(m, inp, out):
        total[0] += out.numel() * m.in_channels * m.kernel_size[0] * m.kernel_size[1] // m.groups

    handles = [m.register_forward_hook(hook) for m in model.modules() if isinstance(m, nn.Conv2d)]
    with torch.no_grad():
        model.outputs(torch.zeros(1, model.input_scale.shape[1], h, w))
    for handle in handles:
        handle.remove()
    return total[0]
