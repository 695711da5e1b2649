// Emitters seen in a blurred mirror reflection (`rig synth --specular`), integrated over the
// reflection's lobe instead of sampled by its jittered rays.
#pragma once

// Why: a pixel traces only n x n reflection rays, so where a lamp globe, or the edge of a
// panel, covers part of a lobe each ray hits it or misses it at random. Reflections of lights
// became clouds of saturated specks that differ between the two cameras, and the stereo
// matcher followed them (noir rooms: depth AbsRel 0.36 in the middle band, against 0.02-0.06
// in the other styles). The rays sample the lobe uniformly in its tangent plane, so the share
// of them that would reach an emitter is the area of its central projection inside the lobe's
// square: computed exactly (polygon clipping), times the share of a few shadow rays into that
// part that are clear. The reflection rays then skip emitters, so each is counted once.

#include <Eigen/Core>

#include "tools/synth/scene.h"

namespace rig::synth {

// A blurred mirror reflection at a surface point: directions mirror + u x + v y with (u, v)
// uniform over [-halfWidth, halfWidth]^2, where x, y, mirror are the columns of `frame`.
struct GlossLobe {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   // just above the surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // surface normal on the viewer's side
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  double halfWidth = 0.1;
};

// Share of the lobe that the emitter's central projection covers, ignoring occlusion, in
// [0, 1]. A sphere's outline is a 16-gon; quads are exact.
double lobeCoverage(const Primitive& emitter, const GlossLobe& lobe);

// Radiance the lobe gathers from every emitter of scene.lights: its emission times its
// coverage times the share of up to five shadow rays into the covered part that reach it.
Eigen::Vector3f emittersInLobe(const Scene& scene, const GlossLobe& lobe);

}  // namespace rig::synth
