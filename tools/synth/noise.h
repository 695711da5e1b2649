// Seeded lattice value noise and fractal sums for the procedural textures of `rig synth`.
#pragma once

// Written here rather than taken from a library: Debian has no packaged procedural-noise library
// for C++, and the renderer must be bit-for-bit reproducible from its seed on every platform,
// which a small integer hash with plain double arithmetic guarantees.

#include <cstdint>

#include <Eigen/Core>

namespace rig::synth {

// 32-bit integer hash (a mix of multiply/xor-shift rounds); well spread even for nearby inputs.
uint32_t hashInts(uint32_t a, uint32_t b = 0, uint32_t c = 0, uint32_t d = 0);
// The hash mapped to [0, 1).
double hashUnit(uint32_t a, uint32_t b = 0, uint32_t c = 0, uint32_t d = 0);

// Value noise in [0, 1] at a 3D point: random values on the integer lattice, blended with a
// quintic fade so the result has continuous first and second derivatives.
double valueNoise(const Eigen::Vector3d& p, uint32_t seed);
// Sum of `octaves` value-noise layers, each twice the frequency and half the amplitude of the
// previous one, normalised back to [0, 1]. `footprint` is the size of the area being averaged
// (a pixel sample's footprint), in units of p: octaves finer than it fade to their mean, which
// is how the textures avoid aliasing (the two cameras see a surface at different scales).
double fractalNoise(const Eigen::Vector3d& p, uint32_t seed, int octaves, double footprint = 0.0);
// 1 for detail of `period` much larger than `footprint`, falling to 0 as the footprint reaches
// the period: the contrast to keep of a pattern that the footprint would alias.
double detailWeight(double period, double footprint);

}  // namespace rig::synth
