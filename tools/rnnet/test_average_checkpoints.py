#!/usr/bin/python3
"""Tests of average_checkpoints.py (ctest -L training, when torch is installed)."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import average_checkpoints  # noqa: E402
import rnnet_model  # noqa: E402
import train  # noqa: E402

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "average_checkpoints.py")


def checkpoint(value, counter=3):
    return {"config": {"tag": value},
            "state_dict": {"w": torch.full((2, 3), float(value)), "bn.running_var": torch.tensor([value * 2.0]),
                           "bn.num_batches_tracked": torch.tensor(counter)}}


class AverageTest(unittest.TestCase):
    def test_weighted_mean_of_every_float_tensor(self):
        out = average_checkpoints.average([checkpoint(1.0), checkpoint(4.0)], [2.0, 1.0])
        self.assertTrue(torch.allclose(out["state_dict"]["w"], torch.full((2, 3), 2.0)))
        self.assertAlmostEqual(float(out["state_dict"]["bn.running_var"]), 4.0, places=6)
        self.assertEqual(int(out["state_dict"]["bn.num_batches_tracked"]), 3)

    def test_averaging_two_real_nets_runs_and_lies_between_them(self):
        torch.manual_seed(0)
        config = dict(train.CONFIG)  # the shipped layout, narrower
        config["full"] = {"widths": [4, 4, 8, 8, 8], "out": 4, "blocks": [1, 1, 1, 1]}
        config["quarter"] = {"widths": [4, 4, 8, 8, 8], "out": 4, "blocks": [1, 1, 1, 1]}
        a, b = rnnet_model.RNNet(config), rnnet_model.RNNet(config)
        out = average_checkpoints.average([{"config": config, "state_dict": a.state_dict()},
                                           {"config": config, "state_dict": b.state_dict()}], [1.0, 1.0])
        name = next(k for k, v in a.state_dict().items() if v.is_floating_point() and v.numel() > 1)
        mid = (a.state_dict()[name] + b.state_dict()[name]) / 2
        self.assertTrue(torch.allclose(out["state_dict"][name], mid, atol=1e-6))
        c = rnnet_model.RNNet(config)
        c.load_state_dict(out["state_dict"])

    def test_mismatched_checkpoints_are_refused(self):
        other = checkpoint(1.0)
        other["state_dict"]["w"] = torch.zeros(3, 3)
        with self.assertRaises(ValueError):
            average_checkpoints.average([checkpoint(1.0), other], [1.0, 1.0])
        with self.assertRaises(ValueError):
            average_checkpoints.average([checkpoint(1.0), checkpoint(2.0)], [0.0, 0.0])

    def test_command_line_writes_the_average_and_fails_cleanly_on_a_missing_file(self):
        with tempfile.TemporaryDirectory() as d:
            a, b, out = (os.path.join(d, n) for n in ("a.pt", "b.pt", "out.pt"))
            torch.save(checkpoint(0.0), a)
            torch.save(checkpoint(3.0), b)
            subprocess.run([sys.executable, SCRIPT, "--out", out, a, b + ":2"], check=True)
            self.assertTrue(torch.allclose(torch.load(out)["state_dict"]["w"], torch.full((2, 3), 2.0)))
            bad = subprocess.run([sys.executable, SCRIPT, "--out", os.path.join(d, "x.pt"), a,
                                  os.path.join(d, "missing.pt")], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertEqual(len(bad.stderr.strip().splitlines()), 1)
            self.assertIn("missing.pt", bad.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "x.pt")))
            self.assertFalse(os.path.exists(os.path.join(d, "x.pt.partial")))


if __name__ == "__main__":
    unittest.main()
