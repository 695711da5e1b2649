// Branch-free float atan2 for mapping millions of directions to equirect texels per map.
#pragma once

#include <cmath>

namespace rig::envlight {

constexpr float kPiF = 3.14159265358979323846f;

// atan(a) for a in [0, 1]: the odd polynomial of Abramowitz & Stegun 4.4.49 (|error| <= 1e-5
// rad). A 512x1024 texel spans 6.1e-3 rad, so this misplaces only directions within 1e-5 rad of
// a texel border, while being several times cheaper than std::atan2 and auto-vectorisable.
inline float atanUnit(float a) {
  const float s = a * a;
  return a *
         (0.9998660f + s * (-0.3302995f + s * (0.1801410f + s * (-0.0851330f + s * 0.0208351f))));
}

// atan2(y, x) in [-pi, pi]; atan2(0, 0) = 0. Written with selects only so loops over it vectorise.
inline float fastAtan2(float y, float x) {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const float big = ax > ay ? ax : ay;
  const float small = ax > ay ? ay : ax;
  // Dividing unconditionally (by at least a tiny number) keeps the loop free of branches.
  const float ratio = small / (big > 1e-30f ? big : 1e-30f);
  float angle = atanUnit(ratio);
  // Each fold is written as select(offset) + select(sign): GCC will not if-convert an arithmetic
  // operation that happens on one side of a select only (it might trap), so that form would
  // keep the loop scalar.
  const bool steep = ay > ax;
  angle = (steep ? 0.5f * kPiF : 0.f) + (steep ? -angle : angle);
  const bool behind = x < 0.f;
  angle = (behind ? kPiF : 0.f) + (behind ? -angle : angle);
  return y < 0.f ? -angle : angle;
}

// atan2(y, x) for x >= 0, i.e. a latitude from (vertical, horizontal length), in [-pi/2, pi/2].
inline float fastLatitude(float y, float horizontal) {
  const float ay = std::fabs(y);
  const float big = horizontal > ay ? horizontal : ay;
  const float small = horizontal > ay ? ay : horizontal;
  const float ratio = small / (big > 1e-30f ? big : 1e-30f);
  float angle = atanUnit(ratio);
  const bool steep = ay > horizontal;
  angle = (steep ? 0.5f * kPiF : 0.f) + (steep ? -angle : angle);
  return y < 0.f ? -angle : angle;
}

}  // namespace rig::envlight
