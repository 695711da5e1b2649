// Specular finishes for `rig synth --specular`: every material gets the weak reflection of a
// real dielectric (varnish, lacquer, paint, leather), some a glossy mirror image.
#pragma once

// Why: purely diffuse renders show black furniture as black, so a net trained on them reads
// the grey sheen of black lacquer in a real or Blender-rendered room (lrg360's bedroom: black
// wardrobes appear sRGB 0.1-0.2 from reflected room light alone) as grey paint. The ground
// truth layers (reflectance = the diffuse albedo, shading = diffuse shading) are unchanged;
// only the radiance gains the reflection, so top.exr is no longer reflectance x shading.

#include <cstdint>

#include "tools/synth/scene.h"

namespace rig::synth {

// Sets Material::specular / gloss / glossBlur on every material of the room (synthesize adds a
// checkerboard only afterwards, so the board stays matte and its corners crisp):
// F0 0.01-0.05 (fabrics and carpets the lowest, matte walls and ceiling low, no mirror part),
// wood, tile and stone floors a glossy part of 0.2-0.7, furniture half of the time 0.3-0.9
// (lacquer, leather, metal frames), else up to 0.3. Draws from its own generator seeded by
// `seed`, so the room and its style stay as they were.
void applySpecularFinish(Scene& scene, uint32_t seed);

// Schlick's Fresnel reflectance for a surface of normal-incidence reflectance f0 seen at
// cosine `cosine` between the view direction and the normal.
double schlickFresnel(double f0, double cosine);

}  // namespace rig::synth
