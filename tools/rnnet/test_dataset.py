#!/usr/bin/python3
"""Tests of the training data's augmentations (dataset.py): recolouring, stereo depth, tone curves,
light patches.

  /usr/bin/python3 tools/rnnet/test_dataset.py      (ctest -L training, when torch is installed)
"""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import dataset  # noqa: E402


def fake_room(h=16, w=32, seed=0, stereo=True, radiance=True):
    """A room as RoomPool keeps it: colour = sRGB(R * S) clipped, planar depth, normals, and the
    unclipped radiance R * S (a third of it above white)."""
    g = torch.Generator().manual_seed(seed)
    refl_lin = torch.rand(3, h, w, generator=g) * 0.9 + 0.05
    shading = torch.rand(1, h, w, generator=g).expand(3, h, w) * 1.5
    rgb = dataset.linear_to_srgb(refl_lin * shading)
    depth = torch.full((1, h, w), 3.0)
    normal = torch.zeros(3, h, w)
    normal[2] = -1.0
    stereo_depth = torch.full((1, h, w), 2.5) if stereo else None
    return (rgb, depth, normal, dataset.linear_to_srgb(refl_lin), stereo_depth,
            refl_lin * shading if radiance else None)


class Pool(dataset.RoomPool):
    """A RoomPool filled in memory instead of from disk."""

    def __init__(self, rooms, roots=("a",), root_of=None, weights=None):
        super().__init__(list(roots), weights)
        self.rooms = [tuple(None if t is None else t.half() for t in r) for r in rooms]
        self.root_of = list(root_of) if root_of is not None else [0] * len(rooms)
        for i, r in enumerate(self.root_of):
            self.members[r].append(i)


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
        rgb, _, _, refl, _, _ = fake_room()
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
        rgb, _, _, refl, _, _ = fake_room(seed=1)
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


class StereoErrorsTest(unittest.TestCase):
    def test_errors_wobble_the_depth_and_carry_border_depths_across_rectangles(self):
        g = torch.Generator().manual_seed(3)
        # A depth that is not linear along rows (a cosine of longitude), so a carried-across
        # rectangle is the only place where a row is exactly linear.
        u = torch.arange(128, dtype=torch.float32)
        depth = (3.0 + torch.cos(u / 128 * 2 * math.pi)).view(1, 1, 128).expand(1, 64, 128).clone()
        out = dataset.stereo_errors(depth, g)
        self.assertEqual(out.shape, depth.shape)
        relative = (out / depth - 1).abs()
        self.assertGreater(float(relative.mean()), 0.005)
        self.assertLess(float(relative.max()), 0.6)
        second = (out[0, :, 2:] - 2 * out[0, :, 1:-1] + out[0, :, :-2]).abs()
        wobble = (depth[0, :, 2:] - 2 * depth[0, :, 1:-1] + depth[0, :, :-2]).abs()
        linear = second < 0.05 * float(wobble.max())
        self.assertGreater(float(linear.float().mean()), 0.002)
        self.assertLess(float(linear.float().mean()), 0.5)

    def test_batches_with_depth_errors_feed_the_wrong_depth_around_the_true_one(self):
        pool = Pool([fake_room(stereo=False)])
        g = torch.Generator().manual_seed(0)
        x, _, _ = dataset.augmented_batch(pool, 2, 1, g, noise_probability=0.0,
                                          depth_error_probability=1.0)
        depth = x[:, 3]
        self.assertFalse(torch.allclose(depth, torch.full_like(depth, 3.0), atol=1e-3))
        self.assertAlmostEqual(float(depth.median()), 3.0, delta=0.3)


class ToneTest(unittest.TestCase):
    def test_filmic_curve_is_increasing_and_compresses_instead_of_clipping(self):
        x = torch.logspace(-3, 1.5, 200)
        y = dataset.filmic_tone(x)
        self.assertTrue(bool((y[1:] > y[:-1]).all()))
        self.assertLess(float(y.max()), 1.0)
        self.assertAlmostEqual(float(dataset.filmic_tone(torch.tensor(0.18))), 0.5, places=5)
        # Near the sRGB encoding in the shadows, well below it at white.
        dark = torch.tensor([0.004, 0.016, 0.03])
        self.assertLess(float((dataset.filmic_tone(dark) - dataset.linear_to_srgb(dark)).abs().max()), 0.02)
        self.assertLess(float(dataset.filmic_tone(torch.tensor(1.0))), 0.85)

    def batch_colour(self, room, tone_probability):
        pool = Pool([room])
        g = torch.Generator().manual_seed(0)
        x, _, _ = dataset.augmented_batch(pool, 1, 1, g, noise_probability=0.0, exposure_range=(0.0, 0.0),
                                          tone_probability=tone_probability, tone_mid_range=(0.0, 0.0),
                                          tone_width_range=(1.78, 1.78))
        return x[0, :3]

    def test_tone_mapped_input_keeps_the_highlights_the_png_clipped(self):
        room = fake_room(w=32)
        radiance = room[5]
        colour = self.batch_colour(room, 1.0)
        self.assertGreater(int((radiance > 1.0).sum()), 50)
        self.assertLess(float(colour.max()), 0.99)
        # The same pixels up to the yaw roll and mirror: sorted values per channel, and the ones
        # above white are told apart (no clip).
        for c in range(3):
            expected = torch.sort(dataset.filmic_tone(radiance[c]).flatten()).values
            got = torch.sort(colour[c].flatten()).values
            self.assertLess(float((got - expected).abs().max()), 2e-3)
            bright = got[expected > float(dataset.filmic_tone(torch.tensor(1.0)))]
            self.assertGreater(float(bright.max() - bright.min()), 0.02)

    def test_without_tone_curve_the_radiance_is_encoded_and_clipped_like_the_png(self):
        room = fake_room(w=32)
        colour = self.batch_colour(room, 0.0)
        expected = torch.sort(room[0].flatten()).values
        self.assertLess(float((torch.sort(colour.flatten()).values - expected).abs().max()), 2e-3)

    def test_rooms_without_radiance_are_tone_mapped_from_the_png(self):
        room = fake_room(w=32, radiance=False)
        colour = self.batch_colour(room, 1.0)
        expected = torch.sort(dataset.filmic_tone(dataset.srgb_to_linear(room[0])).flatten()).values
        self.assertLess(float((torch.sort(colour.flatten()).values - expected).abs().max()), 2e-3)


def floor_and_dome(h=64, w=128):
    """Depth and normals of a camera 1.5 m above a floor, under a dome of radius 4 m whose
    normals (all one slanted direction) make it neither floor nor wall."""
    import rnnet_model
    d = rnnet_model.viewing_directions(h, w)
    floor = d[1] > 0.4
    depth = torch.where(floor, 1.5 / torch.clamp(d[1], min=1e-3), torch.full_like(d[1], 4.0)).unsqueeze(0)
    slanted = torch.tensor([0.6, 0.6, 0.53]) / torch.linalg.norm(torch.tensor([0.6, 0.6, 0.53]))
    normal = torch.where(floor.unsqueeze(0), torch.tensor([0.0, -1.0, 0.0]).view(3, 1, 1),
                         slanted.view(3, 1, 1).expand(3, h, w))
    return depth, normal, floor


class LightPatchTest(unittest.TestCase):
    def test_patches_change_one_plane_by_one_factor(self):
        depth, normal, floor = floor_and_dome()
        image = torch.rand(3, *floor.shape, generator=torch.Generator().manual_seed(1)) + 0.1
        changed_any = 0
        for seed in range(12):
            out = dataset.light_patch(image, depth, normal, torch.Generator().manual_seed(seed))
            gain = out / image
            changed = (gain - 1.0).abs() > 1e-3
            if not bool(changed.any()):
                continue
            changed_any += 1
            # Only floor pixels, the same gain in every channel, within the shadow and sun ranges.
            self.assertFalse(bool((changed.any(0) & ~floor).any()), f"seed {seed}")
            self.assertTrue(torch.allclose(gain[0], gain[1], atol=1e-4))
            self.assertGreaterEqual(float(gain.min()), 0.4 - 1e-4)
            self.assertLessEqual(float(gain.max()), 5.0 + 1e-4)
            # A patch, not the whole floor.
            self.assertLess(int(changed[0].sum()), int(floor.sum()))
        self.assertGreater(changed_any, 2)

    def test_batches_with_patches_keep_the_reflectance_target(self):
        room = fake_room(w=32)
        _, refl, _ = dataset.augmented_batch(Pool([room]), 1, 1, torch.Generator().manual_seed(4),
                                             patch_probability=1.0)
        # Rolled and maybe mirrored, but the same values.
        expected = torch.sort(room[3].flatten()).values
        self.assertLess(float((torch.sort(refl.flatten()).values - expected).abs().max()), 2e-3)

if __name__ == "__main__":
    unittest.main()
