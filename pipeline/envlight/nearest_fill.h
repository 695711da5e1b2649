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
// The same into `nearest` (resized), reusing its storage and a per-thread scratch buffer, so
// repeated maps of one size allocate nothing.
void nearestFilledTexel(const std::vector<uint32_t>& seed, int width, int height,
                        std::vector<uint32_t>& nearest);

}  // namespace rig::envlight
