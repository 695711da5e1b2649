// The dark varnished floor of `rig synth --dark-floor` (see dark_floor.h).
#include "tools/synth/dark_floor.h"

#include <random>

#include "pipeline/core/error.h"
#include "tools/synth/material.h"

namespace rig::synth {

void applyDarkFloor(Scene& scene, uint32_t seed, bool specular) {
  if (scene.materials.size() < 2) throw Error("dark floor: the room has no floor material");
  std::mt19937 rng(seed ^ 0xf100d42bU);
  // Luminance 0.071 x 0.14-0.7: 0.01-0.05.
  Material floor = darkPlanksMaterial("dark varnished planks", 0.14, 0.7, rng);
  if (specular) {
    floor.specular = uniform(rng, 0.04, 0.05);
    floor.gloss = uniform(rng, 0.5, 0.9);
    floor.glossBlur = uniform(rng, 0.08, 0.3);
  }
  scene.materials[1] = floor;
}

}  // namespace rig::synth
