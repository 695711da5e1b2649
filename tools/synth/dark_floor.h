// `rig synth --dark-floor`: a dark varnished wood floor, glossy under --specular.
#pragma once

// Why: lrg360's bedroom has dark herringbone wood (linear albedo about 0.02) under a broad
// clear-coat sheen that brightens it towards grazing view, so most of its light is reflection.
// Our styles' floors are 0.03-0.5, and a net trained on them reads that sheen as paint (our
// floor came out 1.5x the truth there, and 1.4x on our one held-out room with a floor that
// dark). The ground truth stays the diffuse albedo; only the radiance carries the sheen.

#include <cstdint>

#include "tools/synth/scene.h"

namespace rig::synth {

// Replaces the floor (material 1) with dark planks of linear albedo 0.01-0.05 (luminance;
// warm brown, grain accent 0.4-0.7 of the base). With `specular` (call after
// applySpecularFinish) the floor also gets a strong varnish: F0 0.04-0.05, a glossy part of
// 0.5-0.9, blurred by 0.08-0.3 rad. Draws from its own generator seeded by `seed`.
void applyDarkFloor(Scene& scene, uint32_t seed, bool specular);

}  // namespace rig::synth
