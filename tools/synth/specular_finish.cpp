// Specular finishes of `rig synth --specular` (see specular_finish.h).
#include "tools/synth/specular_finish.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace rig::synth {

namespace {

bool isSoftFibre(const Material& m) {
  return m.pattern == Pattern::Fabric || m.pattern == Pattern::Carpet;
}

void finishShell(Material& m, int index, std::mt19937& rng) {
  if (index == 1 && !isSoftFibre(m)) {  // the floor: varnished wood, glazed tile, polished stone
    m.specular = uniform(rng, 0.03, 0.05);
    m.gloss = uniform(rng, 0.2, 0.7);
    m.glossBlur = uniform(rng, 0.04, 0.2);
    return;
  }
  m.specular = uniform(rng, 0.01, 0.04);  // matte walls and ceiling: a sheen, no image
  m.gloss = 0.0;
}

void finishFurniture(Material& m, std::mt19937& rng) {
  if (isSoftFibre(m)) {
    m.specular = uniform(rng, 0.01, 0.025);
    m.gloss = 0.0;
    return;
  }
  m.specular = uniform(rng, 0.03, 0.05);
  m.gloss = uniform(rng) < 0.5 ? uniform(rng, 0.3, 0.9) : uniform(rng, 0.0, 0.3);
  m.glossBlur = uniform(rng, 0.02, 0.2);
}

}  // namespace

void applySpecularFinish(Scene& scene, uint32_t seed) {
  std::mt19937 rng(seed ^ 0x5bec0a7eU);
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    Material& m = scene.materials[i];
    if (i < 3) {
      finishShell(m, static_cast<int>(i), rng);
    } else {
      finishFurniture(m, rng);
    }
  }
}

double schlickFresnel(double f0, double cosine) {
  const double c = std::clamp(cosine, 0.0, 1.0);
  const double m = 1.0 - c;
  return f0 + (1.0 - f0) * m * m * m * m * m;
}

}  // namespace rig::synth
