// The whole processing of one rectified capture pair.
#include "pipeline/process/process.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "pipeline/core/color.h"
#include "pipeline/core/depth_normals.h"
#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/parallel_for.h"
#include "pipeline/envlight/near_field_light.h"
#include "pipeline/insert/sphere_insert.h"
#include "pipeline/rnnet/image_detail.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/run_mirrored.h"
#include "pipeline/rnnet/run_scaled.h"
#include "pipeline/shading/floor_reflection.h"

namespace rig::process {

namespace {

using Clock = std::chrono::steady_clock;

// The stages allocate and free many image-sized buffers. glibc returns blocks above its mmap
// threshold to the kernel on free, so each new one page-faults zeroed pages in again: 0.3-0.4 s
// of system time per 512x1024 run (measured). Keeping freed memory in the heap for reuse costs
// 2 % more peak memory (316 instead of 310 MB, measured).
void keepFreedBuffersForReuse() {
#if defined(__GLIBC__)
  static const bool done = [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)done;
#endif
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void requireCapture(const Capture& capture) {
  requireEquirect(capture.top, "top image");
  requireEquirect(capture.bottom, "bottom image");
  if (capture.top.type() != CV_8UC3 || capture.bottom.type() != CV_8UC3) {
    throw Error("top and bottom images must be 8-bit RGB");
  }
  if (capture.top.size() != capture.bottom.size()) {
    throw Error("top image is " + std::to_string(capture.top.cols) + "x" +
                std::to_string(capture.top.rows) + " but bottom image is " +
                std::to_string(capture.bottom.cols) + "x" + std::to_string(capture.bottom.rows));
  }
  if (!capture.topLinear.empty() &&
      (capture.topLinear.size() != capture.top.size() || capture.topLinear.type() != CV_32FC3)) {
    throw Error("the linear top image must be RGB float of the top image's size");
  }
  if (!capture.depth.empty() &&
      (capture.depth.size() != capture.top.size() || capture.depth.type() != CV_32F)) {
    throw Error("the given depth must be CV_32F of the top image's size");
  }
  if (!capture.normal.empty() &&
      (capture.normal.size() != capture.top.size() || capture.normal.type() != CV_32FC3)) {
    throw Error("the given normals must be CV_32FC3 of the top image's size");
  }
  if (!(capture.baseline > 0.0) || !std::isfinite(capture.baseline)) {
    throw Error("baseline must be a finite number of metres > 0");
  }
}

// Reflectance that explains the image under `shading`, for runs without a network:
// R = I / S, scaled so its 99th percentile is 0.9, clipped to [0, 1].
// Pixels whose normal (CV_32FC3, y down) is within 25 degrees of straight up: the floors.
cv::Mat floorMask(const cv::Mat& normal) {
  const double cos25 = 0.906;
  cv::Mat normalY, mask;
  cv::extractChannel(normal, normalY, 1);
  cv::compare(normalY, -cos25, mask, cv::CMP_LT);
  return mask;
}

cv::Mat reflectanceFromShading(const cv::Mat& image, const cv::Mat& shading) {
  cv::Mat ratio(image.size(), CV_32FC3, cv::Scalar::all(0));
  std::vector<float> values;
  values.reserve(image.total());
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3f i = image.at<cv::Vec3f>(v, u);
      const cv::Vec3f s = shading.at<cv::Vec3f>(v, u);
      cv::Vec3f r;
      for (int c = 0; c < 3; ++c) r[c] = s[c] > 1e-6f ? i[c] / s[c] : 0.f;
      ratio.at<cv::Vec3f>(v, u) = r;
      values.push_back(std::max({r[0], r[1], r[2]}));
    }
  }
  const size_t k = values.size() * 99 / 100;
  std::nth_element(values.begin(), values.begin() + k, values.end());
  const float scale = values[k] > 0.f ? 0.9f / values[k] : 1.f;
  ratio.forEach<cv::Vec3f>([scale](cv::Vec3f& r, const int*) {
    for (int c = 0; c < 3; ++c) r[c] = std::clamp(r[c] * scale, 0.f, 1.f);
  });
  return ratio;
}

// hdr scaled per pixel and channel by after / before (where before > 0): an edit made on the
// 8-bit top's linear values carried over to the HDR top.
cv::Mat scaledLike(const cv::Mat& hdr, const cv::Mat& before, const cv::Mat& after) {
  cv::Mat out = hdr.clone();
  out.forEach<cv::Vec3f>([&](cv::Vec3f& value, const int* at) {
    const cv::Vec3f b = before.at<cv::Vec3f>(at[0], at[1]);
    const cv::Vec3f a = after.at<cv::Vec3f>(at[0], at[1]);
    for (int c = 0; c < 3; ++c) {
      if (b[c] > 0.f) value[c] *= a[c] / b[c];
    }
  });
  return out;
}

// The 8-bit top linearised (the bottom's units): topLinear itself unless a linear HDR top was
// given.
cv::Mat linear8BitTop(const Capture& capture, const ProcessResult& result) {
  return capture.topLinear.empty() ? result.topLinear : srgbToLinear(capture.top);
}

// Fills result.floorReflection and result.diffuseLinear (topLinear without the reflection, or
// topLinear itself when off or none was found) and returns the 8-bit top the net is to see. The
// floor is found from the depth's own normals, since RN-Net's come later; the reflection is
// estimated on the 8-bit pair (what the net sees), also when a linear HDR top is given.
// bottomLinear: the 8-bit bottom linearised; may be empty when the reflection is off.
cv::Mat takeOutFloorReflection(const Capture& capture, const cv::Mat& bottomLinear,
                               const ProcessOptions& options, ProcessResult& result) {
  result.diffuseLinear = result.topLinear;
  if (options.floorReflection.strength <= 0.f) return capture.top;
  shading::FloorReflectionOptions reflectionOptions = options.floorReflection;
  reflectionOptions.threads = options.threads;
  const cv::Mat top8Linear = linear8BitTop(capture, result);
  result.floorReflection = shading::estimateFloorReflection(
      top8Linear, bottomLinear, capture.baseline, result.depth.depth,
      normalsFromDepth(result.depth.depth), reflectionOptions);
  if (result.floorReflection.reflection.empty()) return capture.top;
  const cv::Mat diffuse8Linear =
      shading::removeReflection(top8Linear, result.floorReflection.reflection);
  if (capture.topLinear.empty()) {
    result.diffuseLinear = diffuse8Linear;
  } else {
    // Carried over to the HDR top; the reflection recorded is then in its units too.
    result.diffuseLinear = scaledLike(result.topLinear, top8Linear, diffuse8Linear);
    result.floorReflection.reflection = result.topLinear - result.diffuseLinear;
  }
  return options.floorReflectionForNet ? linearToSrgb8(diffuse8Linear) : capture.top;
}

// A horizontal unit vector perpendicular to the direction of p, for placing a second sphere.
Eigen::Vector3d sideways(const Eigen::Vector3d& p) {
  Eigen::Vector3d side = Eigen::Vector3d::UnitY().cross(p);
  if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
  return side.normalized();
}

}  // namespace

bool glossCorrectionRuns(const ProcessOptions& options, bool depthGiven) {
  switch (options.glossCorrection) {
    case ProcessOptions::GlossMode::On:
      return true;
    case ProcessOptions::GlossMode::Off:
      return false;
    case ProcessOptions::GlossMode::Auto:
      break;
  }
  return depthGiven || options.depth.matcher != depth::Matcher::Sgbm;
}

std::vector<Eigen::Vector3d> automaticProbes(const cv::Mat& depth) {
  const Equirect grid = Equirect::of(depth);
  std::vector<Eigen::Vector3d> probes;
  const int v = grid.height / 2;
  for (int quarter = 0; quarter < 4; ++quarter) {
    const int u = (grid.width / 2 + quarter * grid.width / 4) % grid.width;
    // The nearest surface over a small window, so a thin object does not hide behind a pixel.
    float nearest = 0.f;
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        const float d = depth.at<float>(v + dv, (u + du + grid.width) % grid.width);
        if (d > 0.f && std::isfinite(d) && (nearest == 0.f || d < nearest)) nearest = d;
      }
    }
    if (nearest < 0.8f) continue;
    const double distance = std::max(0.5, 0.5 * nearest);
    probes.push_back(grid.direction(u, v) * distance);
  }
  return probes;
}

ProcessResult processCapture(const Capture& capture, const rnnet::Model* model,
                             const ProcessOptions& options, const Progress& progress) {
  requireCapture(capture);
  keepFreedBuffersForReuse();
  ProcessResult result;
  const int stageCount = 6;
  int stageIndex = 0;
  Clock::time_point started;
  double cpuStarted = 0;
  auto begin = [&](const std::string& stage) {
    if (progress) progress(stage, stageIndex, stageCount);
    ++stageIndex;
    started = Clock::now();
    cpuStarted = processCpuSeconds();
  };
  auto end = [&](const std::string& stage) {
    result.times.push_back({stage, std::chrono::duration<double>(Clock::now() - started).count(),
                            processCpuSeconds() - cpuStarted});
  };

  begin("depth");
  if (capture.depth.empty()) {
    result.depth =
        depth::estimateDepth(capture.top, capture.bottom, capture.baseline, options.depth);
  } else {
    result.depth.depth = capture.depth.clone();
    result.depth.measured = capture.depth > 0.f;
    result.depth.measured.convertTo(result.depth.confidence, CV_32F, 1.0 / 255.0);
  }
  end("depth");

  begin("envlight");
  result.topLinear = capture.topLinear.empty() ? srgbToLinear(capture.top) : capture.topLinear;
  const envlight::NearFieldLight light(result.topLinear, result.depth.depth);
  // Probe points are checked here, before the expensive stages, so a bad one fails fast.
  const std::vector<Eigen::Vector3d> points =
      options.probes.empty() ? automaticProbes(result.depth.depth) : options.probes;
  for (const Eigen::Vector3d& point : points) light.requireProbePoint(point, 0.05);

  // The bottom linearised once: here when the floor reflection reads it, else in the gloss
  // correction's stage (so each stage's time is its own).
  cv::Mat bottomLinear;
  if (options.floorReflection.strength > 0.f) bottomLinear = srgbToLinear(capture.bottom);
  // A glossy floor's mirror image of the room is taken out of the image before reflectance is
  // estimated (the light keeps it: it is light leaving the floor). Its time counts as the
  // envlight stage's.
  const cv::Mat diffuseTop = takeOutFloorReflection(capture, bottomLinear, options, result);
  end("envlight");

  begin("rnnet");
  cv::Mat rnnetReflectance;
  if (model) {
    cv::Mat srgb;
    diffuseTop.convertTo(srgb, CV_32FC3, 1.0 / 255.0);
    rnnet::RunOptions run;
    run.threads = options.threads;
    const auto runNet = [&](const rnnet::RunOptions& runOptions) {
      return options.netMirror ? rnnet::runMirrorAveraged(*model, srgb, result.depth.depth,
                                                          runOptions, options.netHeight)
                               : rnnet::runAtHeight(*model, srgb, result.depth.depth, runOptions,
                                                    options.netHeight);
    };
    if (options.netBase == ProcessOptions::NetBase::ManhattanDepth) {
      run.baseNormals = normals::snapToManhattan(normalsFromDepth(result.depth.depth), capture.top,
                                                 options.manhattan)
                            .normal;
    } else if (options.netBase == ProcessOptions::NetBase::ManhattanNet) {
      run.baseNormals =
          normals::snapToManhattan(runNet(run).normal, capture.top, options.manhattan).normal;
    }
    rnnet::Prediction prediction = runNet(run);
    result.normal = prediction.normal;
    rnnetReflectance = prediction.reflectance;
    // The 8-bit top (what srgb was made from) linearises by table.
    rnnetReflectance = rnnet::transferImageDetail(
        rnnetReflectance, diffuseTop, rnnet::effectiveRunHeight(options.netHeight, srgb.rows),
        options.netDetail);
    result.normalSource = model->isInt8() ? "rnnet int8" : "rnnet float";
  } else {
    result.normal = normalsFromDepth(result.depth.depth);
    result.normalSource = "depth";
  }
  if (!capture.normal.empty()) {
    result.normal = capture.normal.clone();
    result.normalSource = "given";
  } else if (options.manhattanNormals) {
    normals::ManhattanResult snapped =
        normals::snapToManhattan(result.normal, capture.top, options.manhattan);
    result.normal = std::move(snapped.normal);
    result.manhattanYawDegrees = snapped.yawDegrees;
    result.manhattanShare = snapped.snappedShare;
  }
  end("rnnet");

  begin("shading");
  shading::ShadingOptions shadingOptions = options.shading;
  shadingOptions.threads = options.threads;
  result.shadingInitial = shading::shadingMap(result.topLinear, result.depth.depth, result.normal,
                                              shadingOptions, &result.shadingStats);
  if (rnnetReflectance.empty() || options.coarse == ProcessOptions::CoarseReflectance::Shading) {
    result.reflectanceCoarse = reflectanceFromShading(result.diffuseLinear, result.shadingInitial);
  } else if (options.coarse == ProcessOptions::CoarseReflectance::Blend) {
    // The net's shape is scale-free in sMSE: bring it to the image/shading ratio's level first.
    const cv::Mat fromShading = reflectanceFromShading(result.diffuseLinear, result.shadingInitial);
    cv::Mat blend;
    cv::sqrt(fromShading.mul(rnnetReflectance), blend);
    result.reflectanceCoarse = blend;
  } else {
    result.reflectanceCoarse = rnnetReflectance;
  }
  end("shading");

  begin("refine");
  refine::RefineOptions refineOptions = options.refine;
  refineOptions.threads = options.threads;
  if (options.unexplainedWhere == ProcessOptions::UnexplainedWhere::Floors) {
    refineOptions.unexplainedWhere = floorMask(result.normal);
  }
  refine::RefineResult refined = refine::refineIntrinsics(
      result.diffuseLinear, result.reflectanceCoarse, result.shadingInitial, refineOptions);
  result.reflectanceRefined = refined.reflectance;
  result.shadingRefined = refined.shading;
  result.refineEnergy = refined.energy;
  result.refineDataShare = refined.dataShare;
  end("refine");
  if (glossCorrectionRuns(options, !capture.depth.empty())) {
    // Timed on its own, inside the refinement's progress step. Both cameras' 8-bit images and
    // the 8-bit refined reflectance, as the weights were fitted on (an HDR top is in other units
    // than the bottom).
    started = Clock::now();
    cpuStarted = processCpuSeconds();
    if (bottomLinear.empty()) bottomLinear = srgbToLinear(capture.bottom);
    cv::Mat reflectanceSrgb;
    linearToSrgb8(result.reflectanceRefined).convertTo(reflectanceSrgb, CV_32F, 1.0 / 255.0);
    result.gloss =
        refine::glossCorrection(linear8BitTop(capture, result), bottomLinear, result.depth.depth,
                                reflectanceSrgb, capture.baseline, options.threads);
    result.reflectanceRefined = refine::applyGlossCorrection(result.reflectanceRefined,
                                                             result.gloss.factor, options.threads);
    end("gloss");
  }
  if (options.planeFlattening) {
    // Timed on its own, inside the refinement's progress step, like the gloss correction.
    started = Clock::now();
    cpuStarted = processCpuSeconds();
    result.flattening =
        refine::planeFlattening(result.reflectanceRefined, result.normal, result.depth.depth,
                                options.flattening, options.threads);
    result.reflectanceRefined =
        refine::flattenReflectance(result.reflectanceRefined, result.flattening.logField);
    result.shadingRefined =
        refine::unflattenShading(result.shadingRefined, result.flattening.logField);
    end("flatten");
  }

  begin("lighting");
  const int mapHeight = options.mapHeight > 0 ? options.mapHeight : capture.top.rows;
  const cv::Size mapSize(2 * mapHeight, mapHeight);
  // The points are independent and each is one serial map: one point per thread.
  result.probes.resize(points.size());
  parallelFor(static_cast<int>(points.size()), options.threads, 1, [&](int index) {
    const Eigen::Vector3d& point = points[index];
    ProbeResult& probe = result.probes[index];
    probe.point = point;
    // Splats fill the holes a far-from-camera point would otherwise see between lights.
    envlight::MapOptions mapOptions;
    mapOptions.splat = true;
    probe.map = light.illuminationMap(point, mapSize, mapOptions);
    // Spheres must stay clear of the camera: at most a third of their distance from it.
    const double wanted = options.sphereRadius > 0 ? options.sphereRadius : 0.08 * point.norm();
    probe.radius = std::min(wanted, point.norm() / 3.0);
    insert::Sphere mirror{point, probe.radius, insert::Material::Mirror, 0.8f, probe.map};
    std::vector<insert::Sphere> spheres = {mirror};
    const Eigen::Vector3d diffuseCentre = point + sideways(point) * (2.5 * probe.radius);
    try {
      light.requireProbePoint(diffuseCentre, 0.05);
      const cv::Mat diffuseMap = light.illuminationMap(diffuseCentre, cv::Size(128, 64));
      spheres.push_back({diffuseCentre, probe.radius, insert::Material::Diffuse, 0.8f, diffuseMap});
    } catch (const Error&) {
      // No free space beside the mirror sphere: insert it alone.
    }
    probe.composite = insert::insertSpheres(result.topLinear, result.depth.depth, spheres);
  });
  end("lighting");
  return result;
}

}  // namespace rig::process
