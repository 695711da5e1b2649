#!/usr/bin/python3
"""Tests of merge_reflectance.py and of the ensemble nets it builds (ctest -L training, when torch
is installed)."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import merge_reflectance  # noqa: E402
import rnnet_model  # noqa: E402
import test_train_loss  # noqa: E402  (its tiny model)

HERE = os.path.dirname(os.path.abspath(__file__))


def tiny_checkpoint(seed):
    model = test_train_loss.tiny_model(seed)
    return {"config": model.config, "state_dict": model.state_dict()}


def decoder_fine_tune(base, seed):
    """base with its reflectance decoders' weights changed (what --reflectance-only produces)."""
    g = torch.Generator().manual_seed(seed)
    state = {name: t.clone() for name, t in base["state_dict"].items()}
    for name, t in state.items():
        if merge_reflectance.is_reflectance_decoder(name) and t.is_floating_point():
            state[name] = t + 0.3 * torch.randn(t.shape, generator=g)
    return {"config": base["config"], "state_dict": state}


def net(checkpoint):
    model = rnnet_model.RNNet(checkpoint["config"])
    model.load_state_dict(checkpoint["state_dict"])
    model.eval()
    return model


def room(seed):
    g = torch.Generator().manual_seed(seed)
    x = torch.rand(1, 7, 128, 256, generator=g)
    x[:, 4:7] = torch.nn.functional.normalize(x[:, 4:7] - 0.5, dim=1)
    return x


class MergeTest(unittest.TestCase):
    def setUp(self):
        torch.set_grad_enabled(False)
        self.base = tiny_checkpoint(5)
        self.members = [decoder_fine_tune(self.base, 1), decoder_fine_tune(self.base, 2)]

    def test_the_ensemble_averages_its_members_reflectance_and_keeps_the_normals(self):
        merged = net(merge_reflectance.merge([self.base] + self.members))
        x = room(3)
        outputs = [net(c)(x) for c in [self.base] + self.members]
        reflectance, normal = merged(x)
        mean = sum(r for r, _ in outputs) / 3
        self.assertTrue(torch.allclose(reflectance, mean, atol=1e-6))
        # the members really differ, so the mean is not any one of them
        self.assertGreater((outputs[1][0] - outputs[0][0]).abs().max().item(), 0.05)
        self.assertGreater((reflectance - outputs[0][0]).abs().max().item(), 0.01)
        self.assertTrue(torch.equal(normal, outputs[0][1]))
        self.assertEqual(merged.config["reflectance_members"], 3)

    def test_a_member_with_another_encoder_is_refused_by_name(self):
        other = decoder_fine_tune(self.base, 1)
        other["state_dict"]["full.stem.conv.weight"] = other["state_dict"]["full.stem.conv.weight"] + 1e-3
        with self.assertRaisesRegex(ValueError, "checkpoint 2 differs from the first at full.stem.conv.weight"):
            merge_reflectance.merge([self.base, other])

    def test_the_exported_graph_has_every_decoder_and_one_mean(self):
        merged = net(merge_reflectance.merge([self.base] + self.members))
        single = net(self.base)
        graph_merged = rnnet_model.GraphEmitter().emit(merged)
        graph_single = rnnet_model.GraphEmitter().emit(single)
        sigmoids = [n for n in graph_merged["nodes"] if n["op"] == "sigmoid"]
        self.assertEqual(len(sigmoids), 3)
        mean = graph_merged["nodes"][-2]  # the mean, then normalize_facing
        self.assertEqual(mean["op"], "conv")
        self.assertNotIn("net", mean)  # outside both nets: the quantizer leaves it in float
        self.assertEqual(graph_merged["outputs"]["reflectance"], mean["out"])
        convs = lambda g: sum(n["op"] == "conv" for n in g["nodes"])
        decoder_convs = sum(1 for _ in single.full.reflectance.modules() if isinstance(_, torch.nn.Conv2d)) + \
            sum(1 for _ in single.quarter.reflectance.modules() if isinstance(_, torch.nn.Conv2d))
        self.assertEqual(convs(graph_merged), convs(graph_single) + 2 * decoder_convs + 1)

    def test_the_command_line_writes_a_checkpoint_or_one_error_line(self):
        with tempfile.TemporaryDirectory() as d:
            paths = []
            for i, c in enumerate([self.base] + self.members):
                paths.append(os.path.join(d, "m%d.pt" % i))
                torch.save(c, paths[-1])
            out = os.path.join(d, "merged.pt")
            tool = os.path.join(HERE, "merge_reflectance.py")
            subprocess.run([sys.executable, tool, "--out", out] + paths, check=True)
            self.assertEqual(torch.load(out)["config"]["reflectance_members"], 3)
            self.assertFalse(os.path.exists(out + ".partial"))
            bad = subprocess.run([sys.executable, tool, "--out", os.path.join(d, "x.pt"), paths[0],
                                  os.path.join(d, "missing.pt")], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("cannot read checkpoint", bad.stderr)
            self.assertEqual(len(bad.stderr.strip().splitlines()), 1)
            self.assertFalse(os.path.exists(os.path.join(d, "x.pt")))


if __name__ == "__main__":
    unittest.main()
