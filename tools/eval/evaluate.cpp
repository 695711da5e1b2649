// Loading the paired files of `rig eval` and scoring them with the metrics of DESIGN.md.
#include "tools/eval/evaluate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "pipeline/core/color.h"
#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"

namespace rig::eval {

namespace {

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string sizeText(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

cv::Mat requireChannels(cv::Mat image, int channels, const std::string& path, const char* what) {
  if (image.channels() != channels) {
    throw Error(path + ": expected " + what + ", found " + std::to_string(image.channels()) +
                " channel(s)");
  }
  requireEquirect(image, path.c_str());
  return image;
}

void requireExtension(const std::string& path, std::initializer_list<const char*> allowed,
                      const char* what) {
  const std::string ext = extensionOf(path);
  for (const char* candidate : allowed) {
    if (ext == candidate) return;
  }
  std::string list;
  for (const char* candidate : allowed) list += std::string(list.empty() ? "" : " or ") + candidate;
  throw Error(path + ": " + what + " must be " + list);
}

// A metric's own error (e.g. "no valid pixel") does not know the files; add them.
template <typename Compute>
auto namingFiles(const FilePair& files, Compute compute) {
  try {
    return compute();
  } catch (const Error& e) {
    throw Error(files.pred + " vs " + files.gt + ": " + e.what());
  }
}

}  // namespace

cv::Mat loadDepthMap(const std::string& path) {
  requireExtension(path, {".exr"}, "a depth map");
  return requireChannels(readExr(path), 1, path, "a one-channel (Y) depth map");
}

cv::Mat loadNormalMap(const std::string& path) {
  requireExtension(path, {".exr", ".png"}, "a normal map");
  if (extensionOf(path) == ".exr") {
    return requireChannels(readExr(path), 3, path, "an RGB normal map");
  }
  return decodeNormalPng(requireChannels(readPng(path), 3, path, "an RGB normal PNG"));
}

cv::Mat loadReflectance(const std::string& path) {
  requireExtension(path, {".png", ".exr"}, "a reflectance image");
  if (extensionOf(path) == ".png") {
    cv::Mat unit;
    requireChannels(readPng(path), 3, path, "an RGB reflectance PNG")
        .convertTo(unit, CV_32F, 1.0 / 255.0);
    return unit;
  }
  cv::Mat encoded = requireChannels(readExr(path), 3, path, "an RGB reflectance EXR").clone();
  encoded.forEach<cv::Vec3f>([](cv::Vec3f& pixel, const int*) {
    for (int c = 0; c < 3; ++c) {
      const float linear = std::isfinite(pixel[c]) ? std::clamp(pixel[c], 0.f, 1.f) : 0.f;
      pixel[c] = linearToSrgb(linear);
    }
  });
  return encoded;
}

cv::Mat loadIlluminationMap(const std::string& path) {
  requireExtension(path, {".exr"}, "an illumination map");
  return requireChannels(readExr(path), 3, path, "an RGB illumination map");
}

void requireSameSize(const cv::Mat& pred, const std::string& predPath, const cv::Mat& gt,
                     const std::string& gtPath) {
  if (pred.size() == gt.size()) return;
  throw Error("size mismatch: prediction " + predPath + " is " + sizeText(pred) +
              " but ground truth " + gtPath + " is " + sizeText(gt) +
              " (resample the prediction yourself if that is intended)");
}

EvalReport evaluate(const EvalFiles& files) {
  EvalReport report;
  report.files = files;
  if (files.depth) {
    const cv::Mat pred = loadDepthMap(files.depth->pred);
    const cv::Mat gt = loadDepthMap(files.depth->gt);
    requireSameSize(pred, files.depth->pred, gt, files.depth->gt);
    report.depth = namingFiles(*files.depth, [&] {
      return RegionScores<DepthScores>{depthScores(pred, gt, Region::Full),
                                       depthScores(pred, gt, Region::Mid)};
    });
  }
  // The true normals score the predicted ones and split the reflectance errors: read once.
  const cv::Mat gtNormals = files.normalGt.empty() || (!files.normal && files.reflectance.empty())
                                ? cv::Mat()
                                : loadNormalMap(files.normalGt);
  if (files.normal) {
    const cv::Mat pred = loadNormalMap(files.normal->pred);
    const cv::Mat& gt = gtNormals;  // files.normal->gt is files.normalGt
    requireSameSize(pred, files.normal->pred, gt, files.normal->gt);
    report.normalMae = namingFiles(*files.normal, [&] {
      return RegionScores<double>{normalMaeDegrees(pred, gt, Region::Full),
                                  normalMaeDegrees(pred, gt, Region::Mid)};
    });
  }
  // Several predictions often share one ground truth: load it once.
  std::string loadedGtPath;
  cv::Mat gtReflectance;
  for (const NamedPair& entry : files.reflectance) {
    if (entry.files.gt != loadedGtPath) {
      gtReflectance = loadReflectance(entry.files.gt);
      loadedGtPath = entry.files.gt;
    }
    const cv::Mat pred = loadReflectance(entry.files.pred);
    requireSameSize(pred, entry.files.pred, gtReflectance, entry.files.gt);
    ReflectanceScore score{entry.name, entry.files, {}, {}};
    score.smse = namingFiles(entry.files, [&] {
      return RegionScores<double>{reflectanceSmse(pred, gtReflectance, Region::Full),
                                  reflectanceSmse(pred, gtReflectance, Region::Mid)};
    });
    if (!gtNormals.empty()) {
      requireSameSize(gtNormals, files.normalGt, gtReflectance, entry.files.gt);
      score.bySurface = reflectanceErrorBySurface(pred, gtReflectance, gtNormals);
    }
    report.reflectance.push_back(std::move(score));
  }
  for (const NamedPair& entry : files.lights) {
    const cv::Mat pred = loadIlluminationMap(entry.files.pred);
    const cv::Mat gt = loadIlluminationMap(entry.files.gt);
    requireSameSize(pred, entry.files.pred, gt, entry.files.gt);
    report.lights.push_back({entry.name, entry.files,
                             namingFiles(entry.files, [&] { return illuminationPsnr(pred, gt); })});
  }
  return report;
}

}  // namespace rig::eval
