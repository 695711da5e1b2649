// `rig depth`: dense depth, confidence, preview and point cloud from a rectified top/bottom pair.
#include <filesystem>
#include <iostream>
#include <string>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/ply.h"
#include "pipeline/core/point_cloud.h"
#include "pipeline/depth/depth_estimation.h"
#include "pipeline/depth/depth_preview.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace {

rig::depth::Matcher parseMatcher(const std::string& name) {
  if (name == "sgm") return rig::depth::Matcher::Sgm;
  if (name == "sgbm") return rig::depth::Matcher::Sgbm;
  throw rig::cli::UsageError("--matcher: '" + name + "' is neither sgm nor sgbm");
}

int runDepth(int argc, char** argv) {
  rig::cli::Options options(
      "depth",
      "Estimates radial depth (metres) of the top image of a rectified top/bottom equirect pair "
      "and writes DIR/depth.exr, DIR/depth.png (colourised, with a bar in metres), "
      "DIR/confidence.exr (0..1) and DIR/points.ply (coloured from the top image).");
  options.required("top", "IMAGE", "top camera equirect image (8-bit PNG/JPEG, W = 2H)")
      .required("bottom", "IMAGE", "bottom camera equirect image, same size, rectified")
      .required("baseline", "METRES", "distance between the camera centres (> 0)")
      .value("matcher", "sgm|sgbm",
             "sgm: our census SGM with checks and filling; sgbm: OpenCV StereoSGBM baseline "
             "(holes stay 0)",
             "sgm")
      .value("min-depth", "METRES", "nearest depth the disparity search reaches", "0.5")
      .required("out", "DIR", "output folder (written as DIR.partial, then moved into place)");
  if (!options.parse(argc, argv)) return 0;

  rig::depth::DepthOptions depthOptions;
  depthOptions.matcher = parseMatcher(options.text("matcher"));
  depthOptions.minDepth = options.positive("min-depth");
  const double baseline = options.number("baseline");
  // Beyond these the disparity search is empty or a single step: no depth, yet exit 0.
  if (!(baseline > 0 && baseline <= 10)) {
    throw rig::cli::UsageError("--baseline must be in (0, 10] metres");
  }
  if (depthOptions.minDepth > 100) throw rig::cli::UsageError("--min-depth must be at most 100 m");
  const std::string topPath = options.text("top");
  const std::string bottomPath = options.text("bottom");
  const cv::Mat top = rig::readPng(topPath);
  const cv::Mat bottom = rig::readPng(bottomPath);
  const rig::depth::DepthResult result =
      rig::depth::estimateDepth(top, bottom, baseline, depthOptions);

  const std::string out = options.text("out");
  // The results merge into an existing folder: into a rig synth room they would replace its
  // ground-truth depth.exr with our estimate.
  if (std::filesystem::exists(std::filesystem::path(out) / "scene.json")) {
    throw rig::Error(out +
                     ": is a rig synth room (scene.json); writing there would replace its "
                     "ground-truth depth.exr, choose another --out");
  }
  rig::writeFolderAtomically(out, [&](const std::string& partial) {
    const std::filesystem::path dir = partial;
    rig::writeExr((dir / "depth.exr").string(), result.depth);
    rig::writePng((dir / "depth.png").string(), rig::depth::depthPreview(result.depth));
    rig::writeExr((dir / "confidence.exr").string(), result.confidence);
    rig::writePly((dir / "points.ply").string(),
                  rig::pointCloudFromDepth(result.depth, rig::srgbToLinear(top)));
  });
  const double measured = cv::countNonZero(result.measured) / static_cast<double>(top.total());
  std::cout << "wrote depth.exr, depth.png, confidence.exr, points.ply to " << out << " ("
            << result.disparities << " disparities searched, "
            << static_cast<int>(100 * measured + 0.5) << "% of pixels matched)\n";
  return 0;
}

}  // namespace

RIG_COMMAND("depth", "dense depth from the rectified top/bottom pair", runDepth);
