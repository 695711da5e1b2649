"""RN-Net training data: `rig synth` rooms loaded into memory, panorama augmentations, depth noise.

A room folder (tools/rnnet/render_dataset.sh) holds top.png (8-bit sRGB, the input colour),
depth.exr (radial metres), normal.exr (camera frame, facing the camera) and reflectance.png
(8-bit sRGB, the target: `rig eval` scores reflectance on sRGB PNGs), and where the renderer kept
it, top.exr (the linear render before the 8-bit clip; times scene.json's exposure it is top.png
unclipped). Arrays are channel-first float tensors, RGB order (OpenCV reads BGR; flipped here).
"""
import json
import math
import os

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402

import geometry  # noqa: E402
import rnnet_model  # noqa: E402

REQUIRED = ("top.png", "depth.exr", "normal.exr", "reflectance.png")
# Optional: our own stereo depth of the room (`rig depth` on top.png + bottom.png), so the net
# also learns from the depth it will be given in `rig process`, not only from noisy ground truth.
STEREO_DEPTH = "depth_stereo.exr"
# Optional: the render in linear radiance, so that augmentations can re-expose and tone-map it
# without the 8-bit clip (a highlight darkened from a clipped PNG is a flat grey patch).
RADIANCE = "top.exr"


def read_rgb_png(path):
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise RuntimeError(f"cannot read {path}")
    return torch.from_numpy(np.ascontiguousarray(img[:, :, ::-1].transpose(2, 0, 1)).astype(np.float32) / 255.0)


def read_exr(path):
    img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if img is None:
        raise RuntimeError(f"cannot read {path}")
    if img.ndim == 2:
        return torch.from_numpy(img.astype(np.float32)).unsqueeze(0)
    return torch.from_numpy(np.ascontiguousarray(img[:, :, ::-1].transpose(2, 0, 1)).astype(np.float32))


def read_radiance(folder):
    """top.exr times the exposure top.png was encoded with (scene.json), or None without it."""
    path = os.path.join(folder, RADIANCE)
    if not os.path.isfile(path):
        return None
    with open(os.path.join(folder, "scene.json")) as f:
        exposure = float(json.load(f)["exposure"])
    return read_exr(path) * exposure


def load_room(folder):
    """(rgb, depth, normal, reflectance, stereo depth or None, linear radiance or None) tensors of
    one room, (C, H, W)."""
    stereo = os.path.join(folder, STEREO_DEPTH)
    return (read_rgb_png(os.path.join(folder, "top.png")), read_exr(os.path.join(folder, "depth.exr")),
            read_exr(os.path.join(folder, "normal.exr")), read_rgb_png(os.path.join(folder, "reflectance.png")),
            read_exr(stereo) if os.path.isfile(stereo) else None, read_radiance(folder))


def complete_rooms(root):
    """Sorted room folders under root that have every file training reads (finished renders)."""
    if not os.path.isdir(root):
        return []
    out = []
    for name in sorted(os.listdir(root)):
        folder = os.path.join(root, name)
        if name.endswith(".partial") or not os.path.isdir(folder):
            continue
        if all(os.path.isfile(os.path.join(folder, f)) for f in REQUIRED):
            out.append(folder)
    return out


class RoomPool:
    """Rooms in memory (float16), topped up from disk while the renderer is still writing.

    weights: one per root, the share of samples drawn from that root's rooms (renormalised over
    the roots that have rooms yet); None draws every room equally often, whatever its folder.
    Weights keep a style's share fixed as another folder grows (e.g. classic rooms against
    hundreds of new dark ones)."""

    def __init__(self, roots, weights=None):
        self.roots = [roots] if isinstance(roots, str) else list(roots)
        if weights is not None:
            if len(weights) != len(self.roots):
                raise ValueError("%d weights for %d data folders" % (len(weights), len(self.roots)))
            if any(w < 0 for w in weights) or sum(weights) <= 0:
                raise ValueError("weights must be >= 0 with a positive sum: %s" % (weights,))
        self.weights = None if weights is None else [float(w) for w in weights]
        self.folders = []
        self.rooms = []
        self.root_of = []  # index into roots, per room
        self.members = [[] for _ in self.roots]  # indices of each root's rooms, kept by refresh()

    def refresh(self):
        for root_index, root in enumerate(self.roots):
            for folder in complete_rooms(root):
                if folder in self.folders:
                    continue
                try:
                    room = load_room(folder)
                except RuntimeError:
                    continue  # still being written; next refresh
                self.folders.append(folder)
                self.rooms.append(tuple(None if t is None else t.half() for t in room))
                self.root_of.append(root_index)
                self.members[root_index].append(len(self.rooms) - 1)
        return len(self.rooms)

    def pick(self, generator):
        """Index of a room: uniform over rooms, or over the weighted roots' rooms."""
        if self.weights is None:
            return int(torch.randint(len(self.rooms), (1,), generator=generator))
        members = self.members
        weights = torch.tensor([w if members[r] else 0.0 for r, w in enumerate(self.weights)])
        if float(weights.sum()) <= 0:
            raise ValueError("no rooms yet in any folder with a positive weight")
        root = int(torch.multinomial(weights, 1, generator=generator))
        return members[root][int(torch.randint(len(members[root]), (1,), generator=generator))]


def srgb_to_linear(c):
    return torch.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = torch.clamp(c, 0.0, 1.0)
    return torch.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def filmic_tone(linear, mid_stops=0.0, width_stops=1.78):
    """Display values in (0, 1) of linear radiance through a filmic-style tone curve: a logistic
    in stops around middle grey, y = 1 / (1 + exp(-(log2(x / 0.18) - mid_stops) / width_stops)).

    Why: renderers' filmic view transforms (Blender's Filmic: lrg360's bedroom has no clipped
    pixel, its highlights are compressed) and cameras' JPEG curves are S-curves in log exposure,
    not the sRGB encoding with its hard clip at 1. With the defaults it is within 0.04 of the sRGB
    encoding below half of white (mid-tones a little lighter) and compresses above it: white to
    0.80, 16x white to 0.97."""
    stops = torch.log2(torch.clamp(linear, min=1e-7) / 0.18)
    return torch.sigmoid((stops - mid_stops) / width_stops)


def rotate_yaw(normal, angle):
    """Normals (3, H, W) of a panorama whose columns were rolled by `angle` radians of longitude."""
    c, s = math.cos(angle), math.sin(angle)
    x, y, z = normal[0], normal[1], normal[2]
    return torch.stack([c * x + s * z, y, -s * x + c * z])


def gaussian_blur(x, sigma):
    """Separable Gaussian blur of (n, 1, h, w), wrapping in width, replicating in height."""
    radius = max(1, int(3 * sigma))
    t = torch.arange(-radius, radius + 1, dtype=torch.float32)
    k = torch.exp(-0.5 * (t / sigma) ** 2)
    k = k / k.sum()
    x = F.pad(x, (radius, radius, 0, 0), mode="circular")
    x = F.conv2d(x, k.view(1, 1, 1, -1))
    x = F.pad(x, (0, 0, radius, radius), mode="replicate")
    return F.conv2d(x, k.view(1, 1, -1, 1))


def smooth_unit_noise(shape, sigma, generator):
    """Gaussian noise of `shape` (n, 1, h, w) blurred by gaussian_blur(sigma), scaled to unit std."""
    noise = gaussian_blur(torch.randn(shape, generator=generator), sigma)
    return noise / torch.clamp(noise.std(), min=1e-6)


def noisy_depth(depth, generator, max_relative=0.03):
    """The paper's depth augmentation: ground truth plus smoothed Gaussian noise (here relative
    to depth, blurred by a random 1-6 px Gaussian, std up to max_relative after blurring)."""
    sigma = float(torch.empty(1).uniform_(1.0, 6.0, generator=generator))
    noise = smooth_unit_noise(depth.shape, sigma, generator)
    amount = float(torch.empty(1).uniform_(0.0, max_relative, generator=generator))
    return depth * (1.0 + amount * noise)


def stereo_errors(depth, generator):
    """Depth with errors like our stereo's on lrg360's bedroom (session 12, its error map):
    a multiplicative wobble in blobs 10-40 px wide at 256 rows (AbsRel 5-15 % there, against
    1-2 % on rig synth rooms, whose stereo depth is all the net saw of such errors), and 1-3
    rectangles where the matcher carried the depth of their left and right borders straight
    across, as it does over glass doors, their frames and textureless walls and ceilings (the
    truth sees through the glass, the stereo sees the frame). (1, H, W) -> (1, H, W)."""
    h, w = depth.shape[1:]
    sigma = uniform(2.0, 8.0, generator) * h / 256
    noise = smooth_unit_noise((1, 1, h, w), sigma, generator)[0]
    out = depth * torch.exp(uniform(0.02, 0.08, generator) * noise)
    for _ in range(int(torch.randint(1, 4, (1,), generator=generator))):
        rw = max(2, int(uniform(0.03, 0.2, generator) * w))
        rh = max(2, int(uniform(0.05, 0.35, generator) * h))
        u0 = int(torch.randint(w, (1,), generator=generator))
        v0 = int(uniform(0.15, 0.75, generator) * h) - rh // 2
        v0 = min(max(v0, 0), h - rh)
        cols = [(u0 + k) % w for k in range(rw)]
        left, right = out[0, v0:v0 + rh, cols[0]], out[0, v0:v0 + rh, cols[-1]]
        t = torch.linspace(0.0, 1.0, rw).view(1, rw)
        out[0, v0:v0 + rh, cols] = left.view(-1, 1) * (1 - t) + right.view(-1, 1) * t
    return out


def make_input(rgb, depth):
    """(n, 7, h, w) network input: sRGB RGB, depth (m), normals from the depth."""
    return torch.cat([rgb, depth, geometry.depth_normals(depth)], 1)


def downsample(rgb, depth, normal, reflectance, factor):
    if factor == 1:
        return rgb, depth, normal, reflectance
    pool = lambda t: F.avg_pool2d(t, factor)
    n = pool(normal)
    n = n / torch.clamp(torch.linalg.norm(n, dim=1, keepdim=True), min=1e-6)
    return pool(rgb), pool(depth), n, pool(reflectance)


def uniform(low, high, generator):
    return float(torch.empty(1).uniform_(low, high, generator=generator))


def recolour(rgb, refl, generator):
    """recolour_linear() on an sRGB image: (sRGB image clipped like the 8-bit render, sRGB
    reflectance)."""
    linear, out = recolour_linear(srgb_to_linear(rgb), refl, generator)
    return linear_to_srgb(linear), out


def recolour_linear(rgb_lin, refl, generator):
    """A different room with the same light: the render's shading S = I / R (linear, per
    channel) is kept, the reflectance is remapped (desaturated towards grey, a random gamma that
    darkens mid-tones and keeps whites, a small tint), the shading's contrast and colour are
    changed, and the image is recomposed as R' S'. Returns (linear image R' S', sRGB R').

    Why: rig synth rooms are bright and colourful, evenly lit from the ceiling; real rooms (and
    the lrg360 scenes) are often dim, grey and black, lit by lamps and windows. Clipped pixels of
    the render keep S = 1 / R there, a lower bound, so they stay at or below white."""
    refl_lin = srgb_to_linear(refl)
    shading = rgb_lin / torch.clamp(refl_lin, min=1.0 / 255.0)
    grey = (0.2126 * refl_lin[0] + 0.7152 * refl_lin[1] + 0.0722 * refl_lin[2]).unsqueeze(0)
    saturation = uniform(0.0, 1.0, generator) ** 0.7
    out = grey + saturation * (refl_lin - grey)
    out = torch.clamp(out, 0.0, 1.0) ** math.exp(uniform(-0.3, 0.7, generator))
    tint = torch.exp(torch.empty(3, 1, 1).uniform_(-0.08, 0.08, generator=generator))
    out = torch.clamp(out * tint, 0.0, 1.0)
    median = torch.clamp(shading.median(), min=1e-4)
    shading = median * (shading / median) ** math.exp(uniform(-0.2, 0.5, generator))
    shading = shading * torch.exp(torch.empty(3, 1, 1).uniform_(-0.12, 0.12, generator=generator))
    return out * shading, linear_to_srgb(out)


def light_patch(linear, depth, normal, generator):
    """The image with a patch of sunlight (or a shadow) cast on one floor or wall plane: the
    radiance of that plane's pixels inside a soft-edged, sheared window shape (optionally split
    by mullions) is multiplied by one factor, 1.5-5 for sun, 0.4-0.7 for a shadow; reflectance is
    unchanged. Returns the new linear image (the input when no plane is found).

    Why: rig synth's windows are area lights, so its rooms have no sharp sun patches, while real
    rooms (and lrg360's bedroom, whose walls and floor carry them) do; a net that never saw one
    reads it as paint. Texture continues through a patch with the same colour ratio, which is
    what tells light from a poster."""
    _, h, w = depth.shape
    points = depth * rnnet_model.viewing_directions(h, w)
    floor = float(torch.rand(1, generator=generator)) < 0.5
    candidates = (normal[1] < -0.9) if floor else (normal[1].abs() < 0.2)
    candidates = candidates & (depth[0] > 0)
    index = torch.nonzero(candidates.flatten())
    if len(index) < 64:
        return linear
    pick = int(index[int(torch.randint(len(index), (1,), generator=generator))])
    n0 = normal[:, pick // w, pick % w]
    p0 = points[:, pick // w, pick % w]
    offset = (points * n0.view(3, 1, 1)).sum(0) - float((n0 * p0).sum())
    on_plane = ((normal * n0.view(3, 1, 1)).sum(0) > 0.95) & (offset.abs() < 0.05 * depth[0])
    # Plane axes: u horizontal, v the other one (down on walls, a random heading on the floor).
    if floor:
        heading = uniform(0.0, 2 * math.pi, generator)
        u_axis = torch.tensor([math.cos(heading), 0.0, math.sin(heading)])
    else:
        u_axis = torch.linalg.cross(n0, torch.tensor([0.0, 1.0, 0.0]))
        u_axis = u_axis / torch.clamp(torch.linalg.norm(u_axis), min=1e-6)
    v_axis = torch.linalg.cross(n0, u_axis)
    rel = points - p0.view(3, 1, 1)
    u = (rel * u_axis.view(3, 1, 1)).sum(0)
    v = (rel * v_axis.view(3, 1, 1)).sum(0)
    u = u - uniform(-0.8, 0.8, generator) * v  # shear: the sun's slant through the window
    half_u, half_v = uniform(0.25, 1.0, generator), uniform(0.25, 1.0, generator)
    soft = uniform(0.01, 0.08, generator)
    inside = torch.sigmoid((half_u - u.abs()) / soft) * torch.sigmoid((half_v - v.abs()) / soft)
    if float(torch.rand(1, generator=generator)) < 0.5:
        bar = uniform(0.02, 0.06, generator)
        inside = inside * torch.sigmoid((u.abs() - bar) / soft)
        if float(torch.rand(1, generator=generator)) < 0.5:
            inside = inside * torch.sigmoid((v.abs() - bar) / soft)
    if float(torch.rand(1, generator=generator)) < 0.25:
        factor = uniform(0.4, 0.7, generator)
    else:
        factor = math.exp(uniform(math.log(1.5), math.log(5.0), generator))
    gain = 1.0 + (factor - 1.0) * inside * on_plane.float()
    return linear * gain.unsqueeze(0)


def augmented_batch(pool, batch, factor, generator, noise_probability=0.8, recolour_probability=0.0,
                    stereo_probability=0.0, exposure_range=(-0.7, 0.7), tone_probability=0.0,
                    tone_mid_range=(-0.6, 0.6), tone_width_range=(1.5, 2.1), patch_probability=0.0,
                    depth_error_probability=0.0):
    """A training batch (input, reflectance target, normal target) at 1/factor of the render size.

    recolour_probability: share of samples recoloured (recolour_linear()); stereo_probability: share of
    samples of rooms that have our stereo depth that take it as input instead of ground truth
    (those get no extra depth noise: the stereo errors are the real thing); tone_probability:
    share of samples whose colour goes through filmic_tone() with a random middle (stops) and
    width instead of the clipped sRGB encoding (from the unclipped radiance where the room has
    it, else from the decoded PNG); patch_probability: share of samples given a light_patch();
    depth_error_probability: share of samples whose input depth (true or stereo) gets
    stereo_errors() (they get no extra depth noise either)."""
    rgbs, depths, normals, refls, has_real_errors = [], [], [], [], []
    for _ in range(batch):
        i = pool.pick(generator)
        room = [None if t is None else t.float() for t in pool.rooms[i]]
        rgb, depth, normal, refl, stereo = room[:5]
        radiance = room[5] if len(room) > 5 else None
        linear = radiance if radiance is not None else srgb_to_linear(rgb)
        use_stereo = stereo is not None and float(torch.rand(1, generator=generator)) < stereo_probability
        if use_stereo:
            depth = stereo
        with_errors = depth_error_probability > 0 and \
            float(torch.rand(1, generator=generator)) < depth_error_probability
        if with_errors:
            depth = stereo_errors(depth, generator)
        has_real_errors.append(use_stereo or with_errors)  # these get no noisy_depth()
        if float(torch.rand(1, generator=generator)) < recolour_probability:
            linear, refl = recolour_linear(linear, refl, generator)
        if patch_probability > 0 and float(torch.rand(1, generator=generator)) < patch_probability:
            linear = light_patch(linear, room[1], normal, generator)
        w = linear.shape[2]
        shift = int(torch.randint(w, (1,), generator=generator))
        linear, depth, normal, refl = (torch.roll(t, shift, 2) for t in (linear, depth, normal, refl))
        normal = rotate_yaw(normal, shift * 2 * math.pi / w)
        if float(torch.rand(1, generator=generator)) < 0.5:
            # Mirror about the x = 0 plane: longitude -> -longitude, which maps column c to
            # W - 1 - c (pixel centres are symmetric about the image centre); n_x flips.
            linear, depth, normal, refl = (torch.flip(t, [2]) for t in (linear, depth, normal, refl))
            normal = normal * torch.tensor([-1.0, 1.0, 1.0]).view(3, 1, 1)
        exposure = math.exp(uniform(exposure_range[0], exposure_range[1], generator))
        linear = linear * exposure
        if tone_probability > 0 and float(torch.rand(1, generator=generator)) < tone_probability:
            rgb = filmic_tone(linear, uniform(*tone_mid_range, generator), uniform(*tone_width_range, generator))
        else:
            rgb = linear_to_srgb(linear)
        rgbs.append(rgb), depths.append(depth), normals.append(normal), refls.append(refl)
    rgb, depth, normal, refl = (torch.stack(t) for t in (rgbs, depths, normals, refls))
    rgb, depth, normal, refl = downsample(rgb, depth, normal, refl, factor)
    if float(torch.rand(1, generator=generator)) < noise_probability:
        keep = torch.tensor(has_real_errors).view(-1, 1, 1, 1)
        depth = torch.where(keep, depth, noisy_depth(depth, generator))
    return make_input(rgb, depth), refl, normal
