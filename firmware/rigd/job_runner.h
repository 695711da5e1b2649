// rigd's processing worker: takes raw captures from the store's inbox in order, runs the
// pipeline on each (rig::process), writes the results into the store's staging folder and
// commits the capture with its manifest. One thread, so the event loop never waits for it.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "firmware/rigd/locked_store.h"

namespace rig::rnnet {
class Model;
}
namespace rig::calibration {
struct RigCalibration;
}

namespace rig::daemon {

struct JobSettings {
  int processHeight = 512;  // results are processHeight x 2 processHeight
  std::string model;        // "none", a file, or "" for the shipped int8 model
  double baselineM = 0.2;
  int threads = 2;
  int shadingProbeSpacing = 0;  // 0 = the pipeline's default
  // rig.yaml: when the file exists, every raw pair (dual-fisheye frames) is stitched and
  // rectified with it and its baseline used; "" or a missing file = frames are equirects as
  // they are, with baselineM.
  std::string calibration;
  // Called on the worker before each job with its name (tests hold a job with it so that an
  // overlap of capturing and processing does not depend on the machine's speed).
  std::function<void(const std::string&)> beforeJob;
};

struct JobOutcome {
  std::string name;
  bool committed = false;  // captures/<name>/ exists (with results, or raw only)
  bool processed = false;  // with the pipeline's results
  std::string error;       // why processing or storing failed
  std::string dir;
  double seconds = 0;
};

// The model file the settings name: "" = the shipped int8 model (<exe>/../share/rig/models,
// then the source tree's models/), "none" = no model. Throws rig::Error listing where it looked.
std::string resolveModelPath(const std::string& configured);

class JobRunner {
 public:
  // `done` is called on the worker thread after each job.
  JobRunner(LockedStore& store, JobSettings settings, std::function<void(const JobOutcome&)> done);
  ~JobRunner();

  // Loads the model (throws rig::Error naming it) and starts the worker.
  void start();
  // Finishes the job under way (a job cannot be interrupted halfway), then stops.
  void stop();
  void submit(const std::string& name);
  size_t queued() const;
  std::string current() const;  // the job being processed, "" when none

 private:
  void run();
  JobOutcome process(const std::string& name);
  void requireCalibratedCameras(const nlohmann::json& metadata) const;

  LockedStore& store_;
  JobSettings settings_;
  std::function<void(const JobOutcome&)> done_;
  std::unique_ptr<rnnet::Model> model_;
  std::string modelPath_;
  std::string modelSha_;
  std::string calibrationSha_;
  std::shared_ptr<const calibration::RigCalibration> rig_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::string> queue_;
  std::string current_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace rig::daemon
