#!/usr/bin/python3
"""Tests of train.py's objective and its --normal-weight (ctest -L training, when torch is installed)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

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


if __name__ == "__main__":
    unittest.main()
