// Plane flattening of the refined reflectance: one room plane, one paint, at low frequencies.
//
// The refinement keeps in the reflectance the light our shading does not explain: a sun patch
// on a wall, the shadow of a window frame, a lamp's glow on the ceiling, a glossy floor's blurred
// reflections. Those vary slowly across a flat surface; paint changes at sharp edges. So on each
// large plane of the room (floor, ceiling, walls: pixels whose normal is within ~18 degrees of an
// axis of the room and whose point lies at that axis's offset), split into material regions at
// the reflectance's sharp edges, the slow variation of each region's log luminance around its
// median is taken as missed shading: blurred into one field over the plane and divided out of
// the reflectance (and multiplied into the shading, so image = reflectance x shading still holds).
// Texture finer than the blur stays; regions keep their own level. The Retinex assumption, made
// only where geometry says the surface is one flat plane. Measured in pipeline/refine/README.md
// ("Plane flattening").
#pragma once

#include <opencv2/core.hpp>

namespace rig::refine {

struct PlaneFlatteningOptions {
  // Gaussian sigma of the field, pixels at 512 rows (scaled with the image height). 8 was the
  // better of 8 and 15 on 59 held-out rooms (pipeline/refine/README.md, "Plane flattening").
  double sigmaPixels = 8;
  // A material edge: neighbours whose log reflectance differs by more than this in a channel.
  double edgeLog = 0.1;
  // Regions smaller than this share of the image carry no field of their own.
  double minRegionShare = 0.002;
  // A pixel belongs to an axis when its normal is within acos(axisCosine) of it.
  double axisCosine = 0.95;
  // Planes smaller than this share of the image are left alone.
  double minPlaneShare = 0.01;
  // Each plane's field times its blurred membership (the share of the plane's pixels within the
  // blur's reach), summed over the planes and applied everywhere: it fades out at a plane's
  // ragged border and into its holes instead of stopping there (real rooms' normals and depth
  // leave both). false: each plane's field on its own pixels only.
  bool feather = true;
};

struct PlaneFlattening {
  // CV_32F: log of the factor divided out; 0 beyond the blur's reach of every plane (with
  // feathering the planes' fields fade out over 4 sigma around them), and never so low that a
  // channel would pass 1.
  cv::Mat logField;
  int planes = 0;          // planes flattened
  double planeShare = 0;   // share of pixels on them
  double regionShare = 0;  // share of pixels in regions that set the field
};

// The room's axes: vertical (the camera's y, the rig stands upright) and the four horizontal
// directions of the dominant wall yaw (normals::dominantYawDegrees); a plane is an axis's
// pixels whose point X = depth x direction has n.X within 5 % + 3 cm of one of its offsets:
// the medians of the fullest bins of a histogram of n.X over its 1st-99th percentiles (up to
// four per axis, each away from the earlier ones). Regions are 4-connected, joined across the
// seam; the blur wraps the seam. reflectanceLinear: CV_32FC3 in [0, 1]; normal: CV_32FC3 unit
// normals facing the camera (zero or NaN = unknown); depth: CV_32F radial metres (0 or NaN =
// invalid); all the same size, W = 2H. Throws rig::Error naming what is wrong for other sizes or
// types or options out of range. Without any wall normal the horizontal axes are skipped. The
// result does not depend on the thread count.
PlaneFlattening planeFlattening(const cv::Mat& reflectanceLinear, const cv::Mat& normal,
                                const cv::Mat& depth, const PlaneFlatteningOptions& options = {},
                                int threads = 2);

// reflectance / exp(logField), clipped to [0, 1] (a no-op for planeFlattening's field), and
// shading x exp(logField): their product is unchanged. Either may be empty, then the result is
// too; otherwise CV_32FC3 of the field's size, else rig::Error.
cv::Mat flattenReflectance(const cv::Mat& reflectanceLinear, const cv::Mat& logField);
cv::Mat unflattenShading(const cv::Mat& shading, const cv::Mat& logField);

}  // namespace rig::refine
