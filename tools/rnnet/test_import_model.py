#!/usr/bin/python3
"""Tests of import_model.py (ctest -L training, when torch is installed): a net with non-trivial
BatchNorm written to our model file comes back as a checkpoint that computes the same thing."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import dataset  # noqa: E402
import export  # noqa: E402
import import_model  # noqa: E402
import model_file  # noqa: E402
import rnnet_model  # noqa: E402
import train  # noqa: E402

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "import_model.py")


def tiny_config():
    config = dict(train.CONFIG)
    config["full"] = {"widths": [4, 4, 8, 8, 8], "out": 4, "blocks": [1, 1, 1, 1]}
    config["quarter"] = {"widths": [4, 8, 8, 8, 16], "out": 4, "blocks": [1, 1, 1, 1]}
    return config


def sample_input(seed, n=2, h=128, w=256):
    g = torch.Generator().manual_seed(seed)
    rgb = torch.rand(n, 3, h, w, generator=g)
    depth = 1.0 + 3.0 * torch.rand(n, 1, h // 8, w // 8, generator=g)
    depth = torch.nn.functional.interpolate(depth, size=(h, w), mode="bilinear", align_corners=False)
    return dataset.make_input(rgb, depth)


class ImportTest(unittest.TestCase):
    def setUp(self):
        torch.manual_seed(0)
        self.original = rnnet_model.RNNet(tiny_config())
        export.randomize(self.original, 3)
        self.original.eval()
        self.dir = tempfile.TemporaryDirectory()
        self.rnm = os.path.join(self.dir.name, "net.rnm")
        export.export_model_file(self.original, self.rnm)

    def tearDown(self):
        self.dir.cleanup()

    def imported(self):
        graph, blob = model_file.read_model(self.rnm)
        model = rnnet_model.RNNet(graph["config"])
        tracer = import_model._SourceTracer()
        tracer.emit(model)
        tensors = import_model.conv_tensors(graph, blob)
        biases = import_model.load_folded(model, tensors, tracer.sources)
        return model, tensors, biases

    def test_eval_mode_gives_the_original_outputs_and_weights(self):
        model, tensors, _ = self.imported()
        model.eval()
        x = sample_input(1)
        with torch.no_grad():
            for a, b in zip(self.original(x), model(x)):
                self.assertLess(float((a - b).abs().max()), 1e-4)
        self.assertLess(import_model.check_reexport(model, tensors), 1e-6)

    def test_calibrated_batchnorm_keeps_training_mode_close_and_eval_exact(self):
        model, tensors, biases = self.imported()
        x = sample_input(2)
        # Calibrated on the same kind of input, as import_model does on rendered rooms.
        import_model.calibrate_on_inputs(model, biases, [x])
        self.assertLess(import_model.check_reexport(model, tensors), 1e-4)
        with torch.no_grad():
            model.eval()
            reference = [t.clone() for t in model(x)]
            model.train()
            calibrated = model(x)
            # The identity BatchNorm normalises every channel to unit variance in training mode.
            identity, _, _ = self.imported()
            identity.train()
            uncalibrated = identity(x)
        err = lambda out: float((out[0] - reference[0]).abs().mean())  # noqa: E731
        self.assertLess(err(calibrated), 0.01)
        self.assertGreater(err(uncalibrated), 10 * err(calibrated))

    def test_command_line_refuses_an_int8_or_corrupt_file_with_one_line(self):
        bad = os.path.join(self.dir.name, "bad.rnm")
        with open(bad, "wb") as f:
            f.write(b"RNNETMDL" + b"\0" * 30)
        out = os.path.join(self.dir.name, "out.pt")
        r = subprocess.run([sys.executable, SCRIPT, "--model", bad, "--out", out], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("bad.rnm", r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)
        self.assertFalse(os.path.exists(out))
        r = subprocess.run([sys.executable, SCRIPT, "--model", self.rnm, "--out", out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        ckpt = torch.load(out)
        model = rnnet_model.RNNet(ckpt["config"])
        model.load_state_dict(ckpt["state_dict"])


if __name__ == "__main__":
    unittest.main()
