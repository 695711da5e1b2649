// Sunlight through the windows for `rig synth --sun`: sharp bright patches on floor, walls and
// furniture that the room's visible emitters do not explain.
#pragma once

// Why: lrg360's bedroom has sun patches on its concrete walls (a diagonal edge, the shadow of a
// mullion). rig process's near-field shading is built from the panorama, where the sun is not
// visible, so the patch stays in the image / shading ratio and a net that never saw such
// patches keeps them as paint; so did our refinement. With --sun the ground-truth shading
// holds the patch, and the reflectance does not.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tools/synth/scene.h"

namespace rig::synth {

// Aims a sun through one of the room's windows (drawn from a generator seeded by `seed`, so
// the room itself stays as it was): 5-40 degrees above the horizon (long patches that reach the
// walls), within 60 degrees of the window's inward normal, a warm white, strength 2.5-8x the median
// direct shading. Sets scene.sun and returns true; returns false (no sun) for a room without
// windows.
// With tallWindow (rig synth --sun-tall-window), that window's glass is first stretched to run
// from just above the floor to just below the ceiling, a French window or glazed door; its old
// frame and sill stay as a rail across the glass and cast their shadows too. Why: lrg360's
// bedroom is lit through a glazed door, and its sun patch covers most of a wall (about 5 % of
// the panorama, with the shadow of a mullion); our ordinary windows' patches cover 0.1-2.8 %,
// mostly on the floor, and the nets trained with them still keep the bedroom's patch as paint.
bool addSunThroughWindow(Scene& scene, uint32_t seed, bool tallWindow = false);

// Whether the sun reaches `origin` (a point just off a surface): the ray towards the sun
// leaves the room through window glass with nothing in between. False without a sun.
bool sunReaches(const Scene& scene, const Eigen::Vector3d& origin);

}  // namespace rig::synth
