// rig.yaml writer and validating reader (OpenCV FileStorage).
#include "calibration/rig_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include <Eigen/LU>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "calibration/rectification.h"
#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"

namespace rig::calibration {

namespace {

cv::Mat toMat(const Eigen::MatrixXd& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}

void writeLens(cv::FileStorage& fs, const char* name, const lens::FisheyeLens& lens,
               double rmsPixels) {
  fs << name << "{";
  fs << "model"
     << "kannala_brandt";
  fs << "fov_degrees" << lens.fovDegrees;
  fs << "focal" << lens.focal;
  fs << "centre" << toMat(lens.centre);
  fs << "distortion" << toMat(Eigen::Vector4d(lens.distortion.data()));
  fs << "rotation" << toMat(lens.rotation);
  fs << "rms_pixels" << rmsPixels;
  fs << "}";
}

void writeCamera(cv::FileStorage& fs, const char* name, const CameraCalibration& camera) {
  fs << name << "{";
  fs << "serial" << camera.serial;
  fs << "frame_width" << camera.frameWidth;
  fs << "frame_height" << camera.frameHeight;
  writeLens(fs, "front", camera.front, camera.frontRmsPixels);
  writeLens(fs, "rear", camera.rear, camera.rearRmsPixels);
  fs << "}";
}

// Reads fields of one map, naming the file and the dotted field path in every error.
class FieldReader {
 public:
  FieldReader(const std::string& path, cv::FileNode node, std::string prefix)
      : path_(path), node_(node), prefix_(std::move(prefix)) {}

  FieldReader child(const std::string& key) const {
    const cv::FileNode node = field(key);
    if (!node.isMap()) fail(key, "is not a map");
    return FieldReader(path_, node, prefix_ + key + ".");
  }

  double real(const std::string& key) const {
    const cv::FileNode node = field(key);
    if (!node.isReal() && !node.isInt()) fail(key, "is not a number");
    const double value = static_cast<double>(node);
    if (!std::isfinite(value)) fail(key, "is not finite");
    return value;
  }

  int integer(const std::string& key) const {
    const cv::FileNode node = field(key);
    if (!node.isInt()) fail(key, "is not an integer");
    return static_cast<int>(node);
  }

  std::string text(const std::string& key) const {
    const cv::FileNode node = field(key);
    if (!node.isString()) fail(key, "is not a string");
    return static_cast<std::string>(node);
  }

  Eigen::MatrixXd matrix(const std::string& key, int rows, int cols) const {
    const cv::FileNode node = field(key);
    cv::Mat mat;
    try {
      node >> mat;
    } catch (const cv::Exception&) {
      fail(key, "is not a matrix");
    }
    if (mat.rows != rows || mat.cols != cols || mat.channels() != 1) {
      std::ostringstream why;
      why << "must be a " << rows << "x" << cols << " matrix";
      fail(key, why.str());
    }
    mat.convertTo(mat, CV_64F);
    Eigen::MatrixXd out;
    cv::cv2eigen(mat, out);
    if (!out.allFinite()) fail(key, "has non-finite entries");
    return out;
  }

  Eigen::Matrix3d rotation(const std::string& key) const {
    const Eigen::Matrix3d r = matrix(key, 3, 3);
    // Loose tolerance: the file stores doubles in decimal, a real rotation survives it.
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0)
      fail(key, "is not a rotation matrix");
    return r;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw Error(path_ + ": field '" + prefix_ + key + "' " + why);
  }

 private:
  cv::FileNode field(const std::string& key) const {
    const cv::FileNode node = node_[key];
    if (node.empty() || node.isNone()) fail(key, "is missing");
    return node;
  }

  const std::string& path_;
  cv::FileNode node_;
  std::string prefix_;
};

// OpenCV's YAML reader keeps integers in 32 bits and wraps larger ones without a word
// (frame_width: 4294968320 reads as 1024), and its nodes keep no text to check afterwards. So
// the file's text is scanned first: every plain integer token (outside quotes and comments)
// must fit an int, else the line and the value are named.
void refuseWideIntegers(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    bool quoted = false;
    char quote = 0;
    size_t start = std::string::npos;
    for (size_t i = 0; i <= line.size(); ++i) {
      const char c = i < line.size() ? line[i] : ' ';
      if (quoted) {
        if (c == quote) quoted = false;
        continue;
      }
      if (c == '"' || c == '\'') {
        quoted = true;
        quote = c;
        start = std::string::npos;
        continue;
      }
      if (c == '#' && start == std::string::npos) break;
      const bool separator = c == ' ' || c == '\t' || c == ',' || c == '[' || c == ']' ||
                             c == '{' || c == '}' || c == ':' || c == '\r';
      if (!separator) {
        if (start == std::string::npos) start = i;
        continue;
      }
      if (start == std::string::npos) continue;
      const std::string token = line.substr(start, i - start);
      start = std::string::npos;
      const size_t digits = token.find_first_not_of("+-") == 1 ? 1 : 0;
      if (token.size() <= digits ||
          token.find_first_not_of("0123456789", digits) != std::string::npos) {
        continue;  // not a plain integer (a real, a word, a date)
      }
      errno = 0;
      const long long value = std::strtoll(token.c_str(), nullptr, 10);
      if (errno == ERANGE || value > std::numeric_limits<int>::max() ||
          value < std::numeric_limits<int>::min()) {
        throw Error(path + ":" + std::to_string(number) + ": the integer " + token +
                    " does not fit 32 bits (OpenCV would read it wrapped)");
      }
    }
  }
}

lens::FisheyeLens readLens(const FieldReader& in, double& rmsPixels) {
  if (in.text("model") != "kannala_brandt") in.fail("model", "must be kannala_brandt");
  lens::FisheyeLens lens;
  lens.fovDegrees = in.real("fov_degrees");
  if (!(lens.fovDegrees > 0.0 && lens.fovDegrees < 360.0))
    in.fail("fov_degrees", "must be in (0, 360)");
  lens.focal = in.real("focal");
  if (!(lens.focal > 0.0)) in.fail("focal", "must be positive");
  lens.centre = in.matrix("centre", 2, 1);
  const Eigen::Vector4d k = in.matrix("distortion", 4, 1);
  for (int i = 0; i < 4; ++i) lens.distortion[i] = k[i];
  lens.rotation = in.rotation("rotation");
  rmsPixels = in.real("rms_pixels");
  if (rmsPixels < 0.0) in.fail("rms_pixels", "must not be negative");
  // The model must map angle to radius one to one over the lens's field: where r(theta) stops
  // increasing, two directions land on one pixel and the stitched image folds over.
  const double halfFov = lens.fovDegrees * M_PI / 360.0;
  double previous = 0.0;
  for (int step = 1; step <= 200; ++step) {
    const double theta = halfFov * step / 200.0, t2 = theta * theta;
    const double r = theta * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
    if (!(r > previous)) {
      in.fail("distortion", "makes the radius stop increasing at " +
                                std::to_string(static_cast<int>(std::lround(theta * 180 / M_PI))) +
                                " degrees, inside the field of view");
    }
    previous = r;
  }
  return lens;
}

// The lens centres must lie inside the frame they describe.
void requireCentresInFrame(const FieldReader& in, const CameraCalibration& camera) {
  for (const auto& [name, lens] :
       {std::pair<const char*, const lens::FisheyeLens*>{"front", &camera.front},
        std::pair<const char*, const lens::FisheyeLens*>{"rear", &camera.rear}}) {
    const Eigen::Vector2d c = lens->centre;
    if (!(c.x() >= 0 && c.x() < camera.frameWidth && c.y() >= 0 && c.y() < camera.frameHeight)) {
      in.child(name).fail("centre", "lies outside the " + std::to_string(camera.frameWidth) + "x" +
                                        std::to_string(camera.frameHeight) + " frame");
    }
  }
}

CameraCalibration readCamera(const FieldReader& in) {
  CameraCalibration camera;
  camera.serial = in.text("serial");
  camera.frameWidth = in.integer("frame_width");
  camera.frameHeight = in.integer("frame_height");
  if (camera.frameHeight <= 0) in.fail("frame_height", "must be positive");
  if (camera.frameWidth != 2 * camera.frameHeight)
    in.fail("frame_width", "must be twice frame_height (dual-fisheye frame)");
  camera.front = readLens(in.child("front"), camera.frontRmsPixels);
  camera.rear = readLens(in.child("rear"), camera.rearRmsPixels);
  requireCentresInFrame(in, camera);
  return camera;
}

}  // namespace

void writeRigFile(const std::string& path, const RigCalibration& rig) {
  writeAtomically(path, [&](const std::string& tempPath) {
    cv::FileStorage fs(tempPath, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw Error(path + ": cannot be opened for writing");
    fs << "rig_calibration_version" << kRigFileVersion;
    fs << "date" << rig.date;
    writeCamera(fs, "top", rig.top);
    writeCamera(fs, "bottom", rig.bottom);
    fs << "bottom_to_top_rotation" << toMat(rig.bottomToTopRotation);
    fs << "bottom_to_top_translation" << toMat(rig.bottomToTopTranslation);
    fs << "baseline_metres" << rig.baselineMetres;
    fs << "top_rectification" << toMat(rig.topRectification);
    fs << "bottom_rectification" << toMat(rig.bottomRectification);
    fs << "quality"
       << "{";
    fs << "residual_disparity_pixels" << rig.residualDisparityPixels;
    fs << "views_used" << rig.viewsUsed;
    fs << "views_rejected" << rig.viewsRejected;
    fs << "}";
    fs.release();
  });
}

RigCalibration readRigFile(const std::string& path) {
  requireReadableFile(path);
  refuseWideIntegers(path);
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
      throw Error(path + ": not a readable OpenCV YAML file");
  } catch (const cv::Exception&) {
    throw Error(path + ": not a valid rig.yaml (YAML parse error)");
  }
  const cv::FileNode root = fs.root();
  if (!root.isMap()) throw Error(path + ": not a valid rig.yaml (top level is not a map)");
  const FieldReader in(path, root, "");
  const int version = in.integer("rig_calibration_version");
  if (version != kRigFileVersion)
    in.fail("rig_calibration_version", "is " + std::to_string(version) +
                                           ", this build reads version " +
                                           std::to_string(kRigFileVersion));
  RigCalibration rig;
  rig.date = in.text("date");
  rig.top = readCamera(in.child("top"));
  rig.bottom = readCamera(in.child("bottom"));
  rig.bottomToTopRotation = in.rotation("bottom_to_top_rotation");
  rig.bottomToTopTranslation = in.matrix("bottom_to_top_translation", 3, 1);
  rig.baselineMetres = in.real("baseline_metres");
  if (!(rig.baselineMetres > 0.0)) in.fail("baseline_metres", "must be positive");
  if (std::abs(rig.bottomToTopTranslation.norm() - rig.baselineMetres) >
      1e-6 * rig.baselineMetres + 1e-9)
    in.fail("baseline_metres", "differs from the length of bottom_to_top_translation");
  rig.topRectification = in.rotation("top_rectification");
  rig.bottomRectification = in.rotation("bottom_rectification");
  // The rectifications follow from the pose (rectification.h); ones that do not were edited or
  // belong to another rig, and would stitch a pair whose rows do not match.
  const Rectification expected =
      rectifyingRotations(rig.bottomToTopRotation, rig.bottomToTopTranslation);
  if ((expected.top - rig.topRectification).norm() > 1e-5) {
    in.fail("top_rectification", "does not follow from bottom_to_top_rotation and translation");
  }
  if ((expected.bottom - rig.bottomRectification).norm() > 1e-5) {
    in.fail("bottom_rectification", "does not follow from bottom_to_top_rotation and translation");
  }
  const FieldReader quality = in.child("quality");
  rig.residualDisparityPixels = quality.real("residual_disparity_pixels");
  rig.viewsUsed = quality.integer("views_used");
  rig.viewsRejected = quality.integer("views_rejected");
  if (rig.viewsUsed < 0) quality.fail("views_used", "must not be negative");
  if (rig.viewsRejected < 0) quality.fail("views_rejected", "must not be negative");
  return rig;
}

void requireFrameSize(const CameraCalibration& camera, int width, int height,
                      const std::string& path) {
  if (camera.frameWidth == width && camera.frameHeight == height) return;
  throw Error(path + ": calibrated for " + std::to_string(camera.frameWidth) + "x" +
              std::to_string(camera.frameHeight) + " frames, but the frame is " +
              std::to_string(width) + "x" + std::to_string(height));
}

}  // namespace rig::calibration
