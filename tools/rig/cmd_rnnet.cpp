// `rig rnnet`: reflectance and normals of a top image + depth with the RN-Net model (int8 default).
#include <chrono>
#include <filesystem>
#include <iostream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "pipeline/rnnet/depth_normals.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/run_mirrored.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"
#include "tools/rig/rnnet_inputs.h"

namespace {

int runRnnet(int argc, char** argv) {
  rig::cli::Options options(
      "rnnet",
      "Runs RN-Net on a top equirect image and its depth: writes reflectance.exr (linear RGB), "
      "reflectance.png (sRGB), normal.exr (unit camera-frame normals, x right, y down, z forward) "
      "and normal.png (the lrg360 encoding) into DIR. Without --model the shipped int8 model "
      "(models/" RIG_SHIPPED_INT8_MODEL "; with --float models/" RIG_SHIPPED_FLOAT_MODEL
      ") is used, found under "
      "<exe>/../share/rig/models or the source tree the binary was built from.");
  options.required("top", "IMAGE", "top image: 8-bit sRGB PNG, or linear EXR")
      .required("depth", "EXR", "radial depth of the top image (one channel, metres)")
      .value("model", "FILE", "model file (.rnm); default: the shipped model")
      .flag("float", "use the shipped float model instead of the int8 one")
      .flag("mirror",
            "average with a run on the left-right mirrored panorama, as `rig process` does by "
            "default (twice the time, slightly better)")
      .value("threads", "N", "worker threads", "2")
      .required("out", "DIR", "output folder (written as DIR.partial, then moved into place)");
  if (!options.parse(argc, argv)) return 0;
  const long threads = options.integer("threads");
  if (threads < 1 || threads > 256) throw rig::cli::UsageError("--threads must be 1..256");
  const std::string modelPath =
      options.has("model")
          ? options.text("model")
          : rig::cli::findShippedModel(options.flagSet("float") ? rig::cli::kShippedFloatModel
                                                                : rig::cli::kShippedInt8Model);
  const rig::rnnet::Model model = rig::rnnet::Model::load(modelPath);
  const rig::cli::RnnetInputs in =
      rig::cli::loadRnnetInputs(options.text("top"), options.text("depth"));
  const int divisor = model.inputDivisor();
  if (in.srgb.cols != 2 * in.srgb.rows || in.srgb.rows % divisor != 0)
    throw rig::Error(options.text("top") + ": size " + std::to_string(in.srgb.cols) + "x" +
                     std::to_string(in.srgb.rows) + " must have W = 2H with H divisible by " +
                     std::to_string(divisor) + " for " + modelPath);

  const auto start = std::chrono::steady_clock::now();
  rig::rnnet::RunOptions run;
  run.threads = static_cast<int>(threads);
  const bool mirror = options.flagSet("mirror");
  // Height 0: the net runs at the input's own size, as without --mirror.
  const rig::rnnet::Prediction prediction =
      mirror ? rig::rnnet::runMirrorAveraged(model, in.srgb, in.depth, run, 0)
             : model.run(in.srgb, in.depth, run);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string outDir = options.text("out");
  rig::writeFolderAtomically(outDir, [&](const std::string& partial) {
    const std::filesystem::path out(partial);
    rig::writeExr((out / "reflectance.exr").string(), prediction.reflectance);
    rig::writePng((out / "reflectance.png").string(), rig::linearToSrgb8(prediction.reflectance));
    rig::writeExr((out / "normal.exr").string(), prediction.normal);
    rig::writePng((out / "normal.png").string(), rig::encodeNormalPng(prediction.normal));
  });
  std::cout << "rig rnnet: wrote " << outDir << " (" << (model.isInt8() ? "int8" : "float")
            << " model " << modelPath << (mirror ? ", mirror-averaged" : "") << ", " << in.srgb.cols
            << "x" << in.srgb.rows << ", " << seconds << " s)\n";
  return 0;
}

}  // namespace

RIG_COMMAND("rnnet", "reflectance and normals with RN-Net (shipped int8 model by default)",
            runRnnet);
