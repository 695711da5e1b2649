// The processing worker: raw pair -> pipeline -> staging folder -> committed capture.
#include "firmware/rigd/job_runner.h"

#include <chrono>
#include <filesystem>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calibration/rig_file.h"
#include "calibration/rig_stitching.h"
#include "drivers/log.h"
#include "firmware/rigd/daemon_log.h"
#include "firmware/rigd/pair_capture.h"
#include "pipeline/core/checksum.h"
#include "pipeline/core/error.h"
#include "pipeline/process/process.h"
#include "pipeline/process/process_parameters.h"
#include "pipeline/process/result_writer.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/shipped_model.h"

namespace rig::daemon {
namespace {

cv::Mat decodeRgb(const std::string& bytes, const std::string& what) {
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  const cv::Mat bgr = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (bgr.empty()) throw rig::Error(what + ": not a decodable image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

const std::string& fileOf(const storage::RawCapture& raw, const std::string& file,
                          const std::string& name) {
  const auto it = raw.files.find(file);
  if (it == raw.files.end())
    throw rig::Error("capture " + name + ": raw file " + file + " missing");
  return it->second;
}

cv::Mat toProcessingSize(const cv::Mat& image, int height) {
  if (image.rows == height && image.cols == 2 * height) return image;
  cv::Mat resized;
  const int interpolation = image.rows > height ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::resize(image, resized, cv::Size(2 * height, height), 0, 0, interpolation);
  return resized;
}

}  // namespace

std::string resolveModelPath(const std::string& configured) {
  if (configured == "none") return "";
  if (!configured.empty()) return configured;
  return rnnet::findShippedModel(rnnet::kShippedInt8Model, "process.model");
}

JobRunner::JobRunner(LockedStore& store, JobSettings settings,
                     std::function<void(const JobOutcome&)> done)
    : store_(store), settings_(std::move(settings)), done_(std::move(done)) {}

JobRunner::~JobRunner() {
  stop();
}

void JobRunner::start() {
  modelPath_ = resolveModelPath(settings_.model);
  if (!modelPath_.empty()) {
    model_ = std::make_unique<rnnet::Model>(rnnet::Model::load(modelPath_));
    modelSha_ = sha256OfFile(modelPath_);
    if (settings_.processHeight % model_->inputDivisor() != 0) {
      throw rig::Error("process.size: height " + std::to_string(settings_.processHeight) +
                       " is not a multiple of " + std::to_string(model_->inputDivisor()) +
                       ", which " + modelPath_ + " needs");
    }
  }
  if (!settings_.calibration.empty()) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(settings_.calibration, ec)) {
      // Read once: a bad rig.yaml stops rigd at start, naming the file.
      rig_ = std::make_shared<calibration::RigCalibration>(
          calibration::readRigFile(settings_.calibration));
      calibrationSha_ = sha256OfFile(settings_.calibration);
    }
  }
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

// A rig.yaml that names its cameras' serials is only valid for those cameras: one swapped for
// another of the same model would be stitched with the wrong lens model, silently. The pair is
// then kept raw with the reason instead of processed wrong.
void JobRunner::requireCalibratedCameras(const nlohmann::json& metadata) const {
  for (const auto& [role, calibrated] :
       {std::pair<const char*, const std::string*>{"top", &rig_->top.serial},
        std::pair<const char*, const std::string*>{"bottom", &rig_->bottom.serial}}) {
    const nlohmann::json identity =
        metadata.value(role, nlohmann::json::object()).value("identity", nlohmann::json::object());
    const std::string seen = identity.value("serial", std::string());
    if (!calibrated->empty() && !seen.empty() && seen != *calibrated) {
      throw rig::Error(settings_.calibration + " calibrates " + role + " camera " + *calibrated +
                       ", this pair was taken with " + seen + " (recalibrate the rig)");
    }
  }
}

void JobRunner::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void JobRunner::submit(const std::string& name) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(name);
  }
  wake_.notify_all();
}

size_t JobRunner::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

std::string JobRunner::current() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

void JobRunner::run() {
  for (;;) {
    std::string name;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      name = queue_.front();
      queue_.pop_front();
      current_ = name;
    }
    if (settings_.beforeJob) settings_.beforeJob(name);
    const JobOutcome outcome = process(name);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_.clear();
    }
    if (done_) done_(outcome);
  }
}

JobOutcome JobRunner::process(const std::string& name) {
  JobOutcome outcome;
  outcome.name = name;
  const auto begin = std::chrono::steady_clock::now();
  storage::RawCapture raw;
  // The store owns format/version/name/created_utc/files; the daemon's keys sit beside them.
  nlohmann::json extra = {{"software", {{"name", "rigd"}}}};
  std::optional<storage::Staging> staging;
  try {
    raw = store_.with([&](storage::CaptureStore& s) { return s.loadRaw(name); });
    extra["capture"] = raw.metadata;
    extra["calibration"] = calibrationSha_.empty() ? nlohmann::json(nullptr)
                                                   : nlohmann::json{{"path", settings_.calibration},
                                                                    {"sha256", calibrationSha_}};
    nlohmann::json processing = {
        {"size", {{"width", 2 * settings_.processHeight}, {"height", settings_.processHeight}}},
        {"baseline_m", settings_.baselineM},
        {"threads", settings_.threads},
        {"model", modelPath_.empty()
                      ? nlohmann::json("none")
                      : nlohmann::json{{"path", modelPath_}, {"sha256", modelSha_}}}};
    try {
      if (rig_) requireCalibratedCameras(raw.metadata);
      process::Capture capture;
      capture.baseline = settings_.baselineM;
      // With a calibration the frames are dual-fisheye: stitched and rectified to equirects.
      auto equirect = [&](const cv::Mat& frame, calibration::RigCamera camera,
                          const std::string& what) {
        if (!rig_) return frame;
        return calibration::stitchCameraFrame(*rig_, settings_.calibration, camera, frame, what,
                                              true);
      };
      capture.top =
          toProcessingSize(equirect(decodeRgb(fileOf(raw, "top.png", name), name + "/top.png"),
                                    calibration::RigCamera::Top, name + "/top.png"),
                           settings_.processHeight);
      capture.bottom = toProcessingSize(
          equirect(decodeRgb(fileOf(raw, "bottom.png", name), name + "/bottom.png"),
                   calibration::RigCamera::Bottom, name + "/bottom.png"),
          settings_.processHeight);
      if (rig_) {
        capture.baseline = rig_->baselineMetres;
        processing["baseline_m"] = capture.baseline;
        processing["stitched"] = "dual-fisheye frames stitched and rectified with the calibration";
      }
      const auto& exposures = raw.metadata.value("exposures", nlohmann::json::array());
      if (exposures.size() >= 2) {
        std::vector<cv::Mat> images;
        std::vector<int> times;
        for (const auto& e : exposures) {
          const std::string file = e.at("top_file").get<std::string>();
          images.push_back(equirect(decodeRgb(fileOf(raw, file, name), name + "/" + file),
                                    calibration::RigCamera::Top, name + "/" + file));
          times.push_back(e.at("exposure_time_100us").get<int>());
        }
        try {
          capture.topLinear =
              toProcessingSize(mergeBracket(images, times), settings_.processHeight);
          processing["hdr"] = "debevec merge of " + std::to_string(images.size()) + " exposures";
        } catch (const rig::Error& error) {
          // The locked exposure's frame still makes a result; the reason stays on record.
          processing["hdr"] = std::string("not merged, processed from top.png: ") + error.what();
          logTo("process", drivers::LogLevel::Warning, name + ": " + error.what());
        }
      }
      process::ProcessOptions options;
      options.threads = settings_.threads;
      options.shading.threads = settings_.threads;
      options.refine.threads = settings_.threads;
      options.shading.probeSpacing = settings_.shadingProbeSpacing;
      processing.update(
          process::processParameters(options, capture.top.rows, !capture.depth.empty()));
      const process::ProcessResult result = process::processCapture(capture, model_.get(), options);
      staging = store_.with([&](storage::CaptureStore& s) { return s.beginResult(name); });
      process::WriteOptions write;
      write.manifest = {{"format", "rig-process-result"},
                        {"format_version", 1},
                        {"software", {{"name", "rigd"}}},
                        {"parameters", processing}};
      try {
        process::writeProcessResult(result, staging->resultDir(), write);
      } catch (const std::exception& error) {
        // Writing into the store failed (ENOSPC, EIO, a file too large): the store's fault, not
        // the capture's, so it must not be committed as "processing failed" and retired from
        // the inbox; it stays there for the next start, like any other storage failure.
        const std::string why = std::string("writing the results: ") + error.what();
        try {
          store_.with([](storage::CaptureStore& s) {
            s.requireSpace(0);  // throws when less than the reserve is free
            return 0;
          });
        } catch (const storage::StorageFullError& full) {
          throw storage::StorageFullError(why + "; " + full.what(), ENOSPC);
        }
        throw storage::StorageError(why, 0);
      }
      outcome.processed = true;
      processing["normal_source"] = result.normalSource;
    } catch (const storage::StorageError&) {
      throw;
    } catch (const std::exception& error) {
      // The raw pair is kept as a capture of its own, with the reason, so it is not lost and
      // is not processed again at every start.
      outcome.error = std::string("processing failed: ") + error.what();
      processing["error"] = outcome.error;
      if (!staging) {
        staging = store_.with([&](storage::CaptureStore& s) { return s.beginResult(name); });
      }
      std::error_code ec;
      std::filesystem::remove_all(staging->resultDir(), ec);
      std::filesystem::remove_all(staging->resultDir() + ".partial", ec);
    }
    processing["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    extra["processing"] = processing;
    const storage::CaptureInfo info =
        store_.with([&](storage::CaptureStore& s) { return s.commit(*staging, extra); });
    outcome.committed = true;
    outcome.dir = info.dir;
  } catch (const std::exception& error) {
    // A storage failure: the inbox entry stays for the next start; never retried silently.
    outcome.processed = false;
    outcome.error = std::string("storing failed: ") + error.what();
    if (staging && staging->open) {
      try {
        store_.with([&](storage::CaptureStore& s) {
          s.abandon(*staging);
          return 0;
        });
      } catch (const std::exception& again) {
        logTo("jobs", drivers::LogLevel::Error,
              "capture " + name + ": cannot remove its staging folder: " + again.what());
      }
    }
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return outcome;
}

}  // namespace rig::daemon
