// `rig rnnet-quantize`: calibrates a float RN-Net model on rendered rooms and writes the int8
// model.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "pipeline/core/error.h"
#include "pipeline/rnnet/depth_normals.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/quantize.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"
#include "tools/rig/rnnet_inputs.h"

namespace {

int runRnnetQuantize(int argc, char** argv) {
  rig::cli::Options options(
      "rnnet-quantize",
      "Post-training int8 quantization of a float RN-Net model: activation ranges are calibrated "
      "on the first --count room folders (sorted by name) under --calib, each holding top.png and "
      "the depth file (the layout of `rig synth` and tools/rnnet/render_dataset.sh; "
      "depth_stereo.exr, the stereo depth of a rendered pair, is what `rig process` feeds the "
      "net).");
  options.required("model", "FILE", "float model file (.rnm)")
      .required("calib", "DIR", "folder of room folders")
      .value("count", "N", "number of rooms to calibrate on", "16")
      .value("depth-file", "NAME", "each room's depth file", "depth.exr")
      .value("depth-max", "M",
             "farthest depth in metres the int8 input represents (0: the calibration rooms' own; "
             "pipeline/rnnet/quantize.h)",
             "0")
      .value("threads", "N", "worker threads", "2")
      .required("out", "FILE", "int8 model file to write");
  if (!options.parse(argc, argv)) return 0;
  const long count = options.integer("count");
  const long threads = options.integer("threads");
  if (count < 1) throw rig::cli::UsageError("--count must be at least 1");
  if (threads < 1 || threads > 256) throw rig::cli::UsageError("--threads must be 1..256");
  const double depthMax = options.number("depth-max");
  if (!(depthMax >= 0 && depthMax <= 1000))
    throw rig::cli::UsageError("--depth-max must be 0..1000 metres");
  const std::string depthFile = options.text("depth-file");
  if (depthFile.empty() || depthFile.find('/') != std::string::npos)
    throw rig::cli::UsageError("--depth-file must be a file name inside each room folder");
  const rig::rnnet::Model model = rig::rnnet::Model::load(options.text("model"));

  const std::filesystem::path root(options.text("calib"));
  if (!std::filesystem::is_directory(root)) throw rig::Error(root.string() + ": not a folder");
  std::vector<std::filesystem::path> rooms;
  for (const auto& entry : std::filesystem::directory_iterator(root))
    if (std::filesystem::is_regular_file(entry.path() / "top.png") &&
        std::filesystem::is_regular_file(entry.path() / depthFile))
      rooms.push_back(entry.path());
  std::sort(rooms.begin(), rooms.end());
  if (rooms.empty())
    throw rig::Error(root.string() + ": no room folders with top.png and " + depthFile);
  if (rooms.size() > static_cast<size_t>(count)) rooms.resize(count);

  std::vector<rig::rnnet::Tensor> calibration;
  for (const auto& room : rooms) {
    const auto in =
        rig::cli::loadRnnetInputs((room / "top.png").string(), (room / depthFile).string());
    calibration.push_back(
        rig::rnnet::makeNetworkInput(in.srgb, in.depth, model.graph().inputChannels));
  }
  rig::rnnet::QuantizeOptions quantizeOptions;
  quantizeOptions.threads = static_cast<int>(threads);
  quantizeOptions.depthMax = static_cast<float>(depthMax);
  const auto graph = rig::rnnet::quantizeGraph(model, calibration, quantizeOptions);
  rig::rnnet::Model::fromGraph(graph).save(options.text("out"));
  std::cout << "rig rnnet-quantize: wrote " << options.text("out") << " (calibrated on "
            << calibration.size() << " rooms from " << root.string() << ")\n";
  return 0;
}

}  // namespace

RIG_COMMAND("rnnet-quantize", "int8 RN-Net model from a float one, calibrated on rendered rooms",
            runRnnetQuantize);
