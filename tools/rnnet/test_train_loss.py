#!/usr/bin/python3
"""Tests of train.py's objective, its --normal-weight and its --reflectance-only (ctest -L training,
when torch is installed)."""
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import rnnet_model  # noqa: E402
import train  # noqa: E402


def outputs(seed):
    g = torch.Generator().manual_seed(seed)
    refl = torch.rand(2, 3, 8, 16, generator=g).requires_grad_()
    refl_t = torch.rand(2, 3, 8, 16, generator=g)
    normal = torch.nn.functional.normalize(torch.randn(2, 3, 8, 16, generator=g), dim=1).requires_grad_()
    normal_t = torch.nn.functional.normalize(torch.randn(2, 3, 8, 16, generator=g), dim=1)
    return refl, refl_t, normal, normal_t


def gradients(weight, seed=1):
    refl, refl_t, normal, normal_t = outputs(seed)
    loss, lr_loss, ln_loss = train.training_loss(refl, refl_t, normal, normal_t, weight)
    loss.backward()
    return loss.item(), lr_loss.item(), ln_loss.item(), refl.grad, normal.grad


class NormalWeightTest(unittest.TestCase):
    def test_the_loss_is_reflectance_plus_weighted_normal(self):
        loss, lr_loss, ln_loss, _, _ = gradients(2.5)
        self.assertAlmostEqual(loss, lr_loss + 2.5 * ln_loss, places=5)
        self.assertGreater(lr_loss, 0)

    def test_the_weight_scales_the_normal_gradient_only(self):
        _, _, _, refl1, normal1 = gradients(1.0)
        _, _, _, refl3, normal3 = gradients(3.0)
        _, _, _, refl0, normal0 = gradients(0.0)
        self.assertGreater(normal1.abs().max().item(), 0)
        self.assertTrue(torch.allclose(normal3, 3 * normal1, atol=1e-6))
        self.assertEqual(normal0.abs().max().item(), 0)
        self.assertTrue(torch.allclose(refl3, refl1) and torch.allclose(refl0, refl1))

    def test_a_perfect_prediction_has_the_lowest_loss(self):
        refl, refl_t, normal, normal_t = outputs(2)
        perfect, _, _ = train.training_loss(refl_t, refl_t, normal_t, normal_t, 3.0)
        guessed, _, _ = train.training_loss(refl, refl_t, normal, normal_t, 3.0)
        self.assertLess(perfect.item(), guessed.item())
        self.assertAlmostEqual(perfect.item(), -3.0, places=5)  # -N.N* = -1 per pixel, no other term


def tiny_model(seed):
    """train.CONFIG's inputs and bases with narrow nets, BatchNorm statistics made non-trivial."""
    torch.manual_seed(seed)
    config = dict(train.CONFIG)
    config["full"] = {"widths": [4, 4, 8, 8, 8], "out": 4, "blocks": [1, 1, 1, 1]}
    config["quarter"] = {"widths": [4, 8, 8, 8, 8], "out": 4, "blocks": [1, 1, 1, 1]}
    model = rnnet_model.RNNet(config)
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.2, 0.2)
                m.running_var.uniform_(0.5, 2.0)
    return model


def room_batch(seed):
    g = torch.Generator().manual_seed(seed)
    x = torch.rand(2, 7, 128, 256, generator=g)
    x[:, 4:7] = torch.nn.functional.normalize(x[:, 4:7] - 0.5, dim=1)
    refl_t = torch.rand(2, 3, 128, 256, generator=g)
    normal_t = torch.nn.functional.normalize(torch.randn(2, 3, 128, 256, generator=g), dim=1)
    return x, refl_t, normal_t


def eval_outputs(model, x):
    """(reflectance, normal) of the model in eval mode, without a graph."""
    model.eval()
    with torch.no_grad():
        return model(x)


class ReflectanceOnlyTest(unittest.TestCase):
    def steps(self, model, trained, count=3):
        optimizer = torch.optim.Adam(trained, lr=1e-2)
        for i in range(count):
            x, refl_t, normal_t = room_batch(10 + i)
            refl, normal = model(x)
            loss, _, _ = train.training_loss(refl, refl_t, normal, normal_t, 1.0)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()

    def test_only_the_reflectance_decoders_learn_and_the_normals_stay(self):
        model = tiny_model(3)
        x, _, _ = room_batch(99)
        refl_before, normal_before = eval_outputs(model, x)
        state_before = {k: v.clone() for k, v in model.state_dict().items()}
        model.train()  # as train.py leaves it before choosing what to train
        trained = train.hold_all_but_reflectance(model)
        self.assertFalse(model.training)
        self.steps(model, trained)
        refl_after, normal_after = eval_outputs(model, x)
        self.assertTrue(torch.equal(normal_after, normal_before))
        self.assertGreater((refl_after - refl_before).abs().max().item(), 1e-3)
        changed = {k for k, v in model.state_dict().items() if not torch.equal(v, state_before[k])}
        self.assertTrue(changed)
        for k in changed:  # weights of the reflectance decoders only; no running statistic moves
            self.assertRegex(k, r"^(full|quarter)\.reflectance\.")
            self.assertNotIn("running", k)

    def test_a_full_fine_tune_moves_the_normals(self):
        # The contrast that makes the test above mean something: the same steps on every
        # parameter, in training mode, change the normals.
        model = tiny_model(3)
        x, _, _ = room_batch(99)
        _, normal_before = eval_outputs(model, x)
        model.train()
        self.steps(model, list(model.parameters()))
        _, normal_after = eval_outputs(model, x)
        self.assertGreater((normal_after - normal_before).abs().max().item(), 1e-3)

    def test_without_a_model_to_resume_it_is_one_clear_error(self):
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "train.py")
        run = subprocess.run([sys.executable, script, "--data", "/nonexistent", "--out", "/nonexistent/out",
                              "--reflectance-only"], capture_output=True, text=True)
        self.assertEqual(run.returncode, 2)
        self.assertIn("--reflectance-only needs --resume", run.stderr)
        self.assertFalse(os.path.exists("/nonexistent/out"))


if __name__ == "__main__":
    unittest.main()
