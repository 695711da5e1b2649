// Filling the empty texels of an equirect map from the nearest filled texel on the sphere.
#pragma once

#include <cstdint>
#include <vector>

namespace rig::envlight {

constexpr uint32_t kNoTexel = 0xFFFFFFFFu;

// `seed` holds, per texel of a width x height equirect map (row-major), kNoTexel for an empty
// texel and anything else for a filled one. Returns per texel the row-major index of a filled
// texel nearest to it by angle on the sphere: the map wraps across the +-180 deg seam, and
// neighbours across a pole are the texels half a turn away on the same row.
//
// Two raster sweeps of nearest-seed propagation (each texel adopts a neighbour's seed when that
// one is nearer by angle), as in Danielsson's vector distance transform: linear memory access
// and a few table look-ups per texel. It can pick a seed slightly farther than the true nearest
// in rare configurations; it never leaves a texel empty when any texel is filled.
std::vector<uint32_t> nearestFilledTexel(const std::vector<uint32_t>& seed, int width, int height);
// In place: every empty entry of `values` (a width x height map; empty = all bits set, i.e.
// kNoTexel for 32 bits) takes the value of the nearest non-empty entry, as found by
// nearestFilledTexel(). Work and the per-thread scratch grow with the number of empty entries
// only, so a mostly full map is cheap, and repeated maps of one size allocate nothing.
void fillFromNearest(std::vector<uint32_t>& values, int width, int height);
void fillFromNearest(std::vector<uint64_t>& values, int width, int height);

}  // namespace rig::envlight
