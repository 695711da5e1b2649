// Loading the paired files of `rig eval` and scoring them with the metrics of DESIGN.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tools/eval/layout.h"
#include "tools/eval/metrics.h"
#include "tools/eval/surface_split.h"

namespace rig::eval {

// Loaders: each throws rig::Error naming the file when it is missing, unreadable, not a 2:1
// equirect image, or has the wrong channel count for what it should hold.
cv::Mat loadDepthMap(const std::string& path);  // EXR "Y" -> CV_32FC1 metres
// normal.exr (RGB = unit xyz) or a PNG in the lrg360 encoding -> CV_32FC3, (0,0,0) = none.
cv::Mat loadNormalMap(const std::string& path);
// sRGB PNG (RGBA alpha ignored) -> CV_32FC3 in [0, 1]; a linear EXR is sRGB-encoded first
// (without 8-bit rounding) so both score on the same sRGB values.
cv::Mat loadReflectance(const std::string& path);
cv::Mat loadIlluminationMap(const std::string& path);  // RGB EXR -> CV_32FC3 linear

// Throws rig::Error naming both files and sizes unless the images have one size: predictions
// are never resampled to the ground truth silently.
void requireSameSize(const cv::Mat& pred, const std::string& predPath, const cv::Mat& gt,
                     const std::string& gtPath);

template <typename Score>
struct RegionScores {
  Score full;
  Score mid;
};

struct ReflectanceScore {
  std::string name;  // "refined", "coarse" or "given"
  FilePair files;
  RegionScores<double> smse;
  std::vector<SurfaceError> bySurface;  // the full sMSE split; empty without true normals
};

// An illumination map is scored whole: its pole rows are real light, not a camera artefact.
struct LightScore {
  std::string name;
  FilePair files;
  double psnrDb = 0;
};

struct EvalReport {
  EvalFiles files;
  std::optional<RegionScores<DepthScores>> depth;
  std::optional<RegionScores<double>> normalMae;  // degrees
  std::vector<ReflectanceScore> reflectance;
  std::vector<LightScore> lights;
};

EvalReport evaluate(const EvalFiles& files);

}  // namespace rig::eval
