// `rig rnnet`: reflectance and normals of a top image + depth with the RN-Net model (int8 default).
#include <chrono>
#include <filesystem>
#include <iostream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "pipeline/process/process.h"
#include "pipeline/rnnet/depth_normals.h"
#include "pipeline/rnnet/image_detail.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/run_mirrored.h"
#include "pipeline/rnnet/run_scaled.h"
#include "pipeline/rnnet/shipped_model.h"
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
      .value("net-height", "H",
             "run the net at H x 2H, the size the shipped nets were trained at, and enlarge its "
             "outputs to the input's size, as `rig process` does; 0 = at the input's size "
             "(a larger H does too)",
             std::to_string(rig::process::ProcessOptions().netHeight))
      .value("detail", "A",
             "when the net runs reduced, put the image's fine detail back into the enlarged "
             "reflectance, (image / image at the net's size)^A, as `rig process` does by default "
             "with A = 1; 0 = plain enlargement",
             "0")
      .value("threads", "N", "worker threads", "2")
      .required("out", "DIR", "output folder (written as DIR.partial, then moved into place)");
  if (!options.parse(argc, argv)) return 0;
  const long threads = options.integer("threads");
  if (threads < 1 || threads > 256) throw rig::cli::UsageError("--threads must be 1..256");
  const long netHeight = options.integer("net-height");
  if (netHeight < 0 || netHeight > 8192) throw rig::cli::UsageError("--net-height must be 0..8192");
  const double detail = options.number("detail");
  if (!(detail >= 0.0 && detail <= 2.0)) throw rig::cli::UsageError("--detail must be 0..2");
  const std::string modelPath =
      options.has("model")
          ? options.text("model")
          : rig::rnnet::findShippedModel(options.flagSet("float") ? rig::rnnet::kShippedFloatModel
                                                                  : rig::rnnet::kShippedInt8Model,
                                         "rnnet", "pass --model");
  const rig::rnnet::Model model = rig::rnnet::Model::load(modelPath);
  const rig::cli::RnnetInputs in =
      rig::cli::loadRnnetInputs(options.text("top"), options.text("depth"));
  const int divisor = model.inputDivisor();
  if (in.srgb.cols != 2 * in.srgb.rows || in.srgb.rows % divisor != 0)
    throw rig::Error(options.text("top") + ": size " + std::to_string(in.srgb.cols) + "x" +
                     std::to_string(in.srgb.rows) + " must have W = 2H with H divisible by " +
                     std::to_string(divisor) + " for " + modelPath);
  if (netHeight % divisor != 0)
    throw rig::Error("--net-height " + std::to_string(netHeight) + " is not a multiple of " +
                     std::to_string(divisor) + ", which " + modelPath + " needs");
  // Why not the input's size by default: at 512 rows every object covers twice the pixels the
  // net saw in training (pipeline/rnnet/run_scaled.h); on rig synth's held-out rooms at 512x1024
  // the shipped net's reflectance sMSE is 2-3x worse run at 512 than at 256 (docs step 3m).
  const int runHeight = rig::rnnet::effectiveRunHeight(static_cast<int>(netHeight), in.srgb.rows);

  const auto start = std::chrono::steady_clock::now();
  rig::rnnet::RunOptions run;
  run.threads = static_cast<int>(threads);
  const bool mirror = options.flagSet("mirror");
  rig::rnnet::Prediction prediction =
      mirror ? rig::rnnet::runMirrorAveraged(model, in.srgb, in.depth, run, runHeight)
             : rig::rnnet::runAtHeight(model, in.srgb, in.depth, run, runHeight);
  prediction.reflectance =
      rig::rnnet::transferImageDetail(prediction.reflectance, in.srgb, runHeight, detail);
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
            << "x" << in.srgb.rows << ", net at "
            << (runHeight > 0 ? std::to_string(2 * runHeight) + "x" + std::to_string(runHeight)
                              : std::string("that size"))
            << ", " << seconds << " s)\n";
  return 0;
}

}  // namespace

RIG_COMMAND("rnnet", "reflectance and normals with RN-Net (shipped int8 model by default)",
            runRnnet);
