"""Normals from a depth panorama by one-sided finite differences (the RN-Net normal base).

The C++ twin is rig::normalsFromDepth (pipeline/core/depth_normals.h); both must give the
same result: tests/rnnet_quality compares it with a golden file this module writes
(make_depth_normal_golden.py), and end to end the C++ float model on lrg360 bedroom matched
PyTorch with this module to 1.4e-6 (docs/rnnet-training.md). For each pixel the 3D point is
P = depth * direction (DESIGN.md equirect conventions); along width (wrapping at the seam) and
height (no wrap) the neighbour whose depth is closer is used for the difference, so normals do
not smear across depth edges; the normal is the unit cross product of the two differences,
turned to face the camera. Pixels whose depth or difference neighbours are not positive and
finite get the zero vector.
"""
import torch

from rnnet_model import viewing_directions


def depth_normals(depth):
    """depth (n, 1, h, w) metres -> (n, 3, h, w) unit normals facing the camera (or zero)."""
    n, _, h, w = depth.shape
    valid = torch.isfinite(depth) & (depth > 0)
    d = torch.where(valid, depth, torch.zeros_like(depth))
    dirs = viewing_directions(h, w, depth.device).unsqueeze(0)
    p = d * dirs

    def pick(p_prev, p_next, d_prev, d_next, ok_prev, ok_next):
        use_next = ok_next & (~ok_prev | ((d_next - d).abs() <= (d - d_prev).abs()))
        diff = torch.where(use_next, p_next - p, p - p_prev)
        return diff, ok_prev | ok_next

    du, ok_u = pick(torch.roll(p, 1, 3), torch.roll(p, -1, 3), torch.roll(d, 1, 3), torch.roll(d, -1, 3),
                    torch.roll(valid, 1, 3), torch.roll(valid, -1, 3))
    false_row = torch.zeros_like(valid[:, :, :1])
    zero_row = torch.zeros_like(p[:, :, :1])
    zero_depth_row = torch.zeros_like(d[:, :, :1])
    p_up = torch.cat([zero_row, p[:, :, :-1]], 2)
    p_down = torch.cat([p[:, :, 1:], zero_row], 2)
    d_up = torch.cat([zero_depth_row, d[:, :, :-1]], 2)
    d_down = torch.cat([d[:, :, 1:], zero_depth_row], 2)
    ok_up = torch.cat([false_row, valid[:, :, :-1]], 2)
    ok_down = torch.cat([valid[:, :, 1:], false_row], 2)
    dv, ok_v = pick(p_up, p_down, d_up, d_down, ok_up, ok_down)
    normal = torch.cross(du, dv, dim=1)
    length = torch.linalg.norm(normal, dim=1, keepdim=True)
    good = valid & ok_u & ok_v & (length > 1e-12)
    normal = normal / torch.clamp(length, min=1e-12)
    facing = torch.where((normal * dirs).sum(dim=1, keepdim=True) > 0, -1.0, 1.0)
    return torch.where(good, normal * facing, torch.zeros_like(normal))
