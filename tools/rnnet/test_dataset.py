#!/usr/bin/python3
"""Tests of the training data's augmentations (dataset.py): recolouring and stereo depth.

  /usr/bin/python3 tools/rnnet/test_dataset.py      (ctest -L training, when torch is installed)
"""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import dataset  # noqa: E402


def fake_room(h=16, w=32, seed=0, stereo=True):
    """A room as RoomPool keeps it: colour = sRGB(R * S) clipped, planar depth, normals."""
    g = torch.Generator().manual_seed(seed)
    refl_lin = torch.rand(3, h, w, generator=g) * 0.9 + 0.05
    shading = torch.rand(1, h, w, generator=g).expand(3, h, w) * 1.5
    rgb = dataset.linear_to_srgb(refl_lin * shading)
    depth = torch.full((1, h, w), 3.0)
    normal = torch.zeros(3, h, w)
    normal[2] = -1.0
    stereo_depth = torch.full((1, h, w), 2.5) if stereo else None
    return (rgb, depth, normal, dataset.linear_to_srgb(refl_lin), stereo_depth)


class Pool(dataset.RoomPool):
    """A RoomPool filled in memory instead of from disk."""

    def __init__(self, rooms, roots=("a",), root_of=None, weights=None):
        super().__init__(list(roots), weights)
        self.rooms = [tuple(None if t is None else t.half() for t in r) for r in rooms]
        self.root_of = list(root_of) if root_of is not None else [0] * len(rooms)


class WeightedSamplingTest(unittest.TestCase):
    def counts(self, pool, n=4000):
        g = torch.Generator().manual_seed(5)
        per_root = [0] * len(pool.roots)
        for _ in range(n):
            per_root[pool.root_of[pool.pick(g)]] += 1
        return [c / n for c in per_root]

    def test_uniform_without_weights_follows_room_counts(self):
        pool = Pool([fake_room(seed=i) for i in range(10)], roots=("a", "b"), root_of=[0] * 8 + [1] * 2)
        share = self.counts(pool)
        self.assertAlmostEqual(share[0], 0.8, delta=0.03)

    def test_weights_set_the_share_of_each_folder_whatever_its_size(self):
        pool = Pool([fake_room(seed=i) for i in range(10)], roots=("a", "b"), root_of=[0] * 8 + [1] * 2,
                    weights=[1.0, 3.0])
        share = self.counts(pool)
        self.assertAlmostEqual(share[1], 0.75, delta=0.03)

    def test_a_folder_without_rooms_yet_gives_its_share_to_the_others(self):
        pool = Pool([fake_room(seed=i) for i in range(4)], roots=("a", "b", "c"), root_of=[0, 0, 2, 2],
                    weights=[1.0, 5.0, 1.0])
        share = self.counts(pool)
        self.assertEqual(share[1], 0.0)
        self.assertAlmostEqual(share[0], 0.5, delta=0.04)

    def test_bad_weights_are_refused(self):
        with self.assertRaises(ValueError):
            dataset.RoomPool(["a", "b"], [1.0])
        with self.assertRaises(ValueError):
            dataset.RoomPool(["a"], [-1.0])
        with self.assertRaises(ValueError):
            dataset.RoomPool(["a", "b"], [0.0, 0.0])


class RecolourTest(unittest.TestCase):
    def test_image_is_the_new_reflectance_times_the_new_shading(self):
        rgb, _, _, refl, _ = fake_room()
        g = torch.Generator().manual_seed(3)
        new_rgb, new_refl = dataset.recolour(rgb, refl, g)
        self.assertEqual(new_rgb.shape, rgb.shape)
        self.assertTrue(bool(((new_refl >= 0) & (new_refl <= 1)).all()))
        self.assertTrue(bool(((new_rgb >= 0) & (new_rgb <= 1)).all()))
        self.assertFalse(torch.allclose(new_refl, refl, atol=1e-3))
        # Where the recomposed image is not clipped, I' / R' is one shading map per channel that
        # is a power of the old one times a tint: its log is affine in the old log shading.
        old_s = dataset.srgb_to_linear(rgb) / dataset.srgb_to_linear(refl)
        new_s = dataset.srgb_to_linear(new_rgb) / torch.clamp(dataset.srgb_to_linear(new_refl), min=1e-4)
        ok = (new_rgb < 0.99) & (new_rgb > 0.02) & (dataset.srgb_to_linear(new_refl) > 0.02)
        for c in range(3):
            x = torch.log(old_s[c][ok[c]])
            y = torch.log(new_s[c][ok[c]])
            a = torch.stack([x, torch.ones_like(x)], 1)
            fit = torch.linalg.lstsq(a, y.unsqueeze(1)).solution
            residual = (a @ fit).squeeze(1) - y
            self.assertLess(float(residual.abs().max()), 0.05, f"channel {c}")
            self.assertGreater(float(fit[0]), math.exp(-0.2) - 0.01)
            self.assertLess(float(fit[0]), math.exp(0.5) + 0.01)

    def test_reflectance_gets_greyer_or_darker_on_average(self):
        rgb, _, _, refl, _ = fake_room(seed=1)
        g = torch.Generator().manual_seed(5)
        spread = lambda r: float((r - r.mean(0, keepdim=True)).abs().mean())
        spreads, means = [], []
        for _ in range(40):
            _, new_refl = dataset.recolour(rgb, refl, g)
            spreads.append(spread(new_refl))
            means.append(float(dataset.srgb_to_linear(new_refl).mean()))
        self.assertLess(sum(spreads) / 40, spread(refl))
        self.assertLess(sum(means) / 40, float(dataset.srgb_to_linear(refl).mean()))


class StereoDepthTest(unittest.TestCase):
    def test_stereo_depth_replaces_ground_truth_without_extra_noise(self):
        pool = Pool([fake_room()])
        g = torch.Generator().manual_seed(0)
        x, _, _ = dataset.augmented_batch(pool, 2, 1, g, noise_probability=1.0, stereo_probability=1.0)
        self.assertTrue(torch.allclose(x[:, 3], torch.full_like(x[:, 3], 2.5), atol=1e-3))

    def test_ground_truth_depth_gets_the_noise(self):
        pool = Pool([fake_room()])
        g = torch.Generator().manual_seed(0)
        x, _, _ = dataset.augmented_batch(pool, 2, 1, g, noise_probability=1.0, stereo_probability=0.0)
        self.assertAlmostEqual(float(x[:, 3].mean()), 3.0, delta=0.1)
        self.assertFalse(torch.allclose(x[:, 3], torch.full_like(x[:, 3], 2.5), atol=0.4))

    def test_rooms_without_stereo_depth_use_ground_truth(self):
        pool = Pool([fake_room(stereo=False)])
        g = torch.Generator().manual_seed(0)
        x, _, _ = dataset.augmented_batch(pool, 1, 1, g, noise_probability=0.0, stereo_probability=1.0)
        self.assertTrue(torch.allclose(x[:, 3], torch.full_like(x[:, 3], 3.0)))


if __name__ == "__main__":
    unittest.main()
