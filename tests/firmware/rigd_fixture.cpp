// The rigd test helpers.
#include "tests/firmware/rigd_fixture.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/rigd/daemon_log.h"
#include "tests/support/program_launcher.h"

namespace rig::testing {

TempDir::TempDir(const std::string& name) {
  path_ =
      (std::filesystem::temp_directory_path() / ("rigd-" + name + "-" + std::to_string(::getpid())))
          .string();
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

cv::Mat testImage(int height, uint64_t seed, int shift) {
  cv::Mat noise(height, 2 * height, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 1.2);
  // Brighter towards the ceiling, like a lit room, so shading has a gradient to find.
  for (int y = 0; y < height; ++y) {
    const double gain = 1.2 - 0.6 * y / height;
    for (int x = 0; x < 2 * height; ++x) {
      auto& p = smooth.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] * gain);
    }
  }
  if (shift == 0) return smooth;
  cv::Mat shifted = smooth.clone();
  for (int y = 0; y < height; ++y) {
    const int source = std::min(height - 1, y + shift);  // the bottom camera sees rows higher
    smooth.row(source).copyTo(shifted.row(y));
  }
  return shifted;
}

int64_t writeRecording(const std::string& dir, const RecordingSpec& spec) {
  std::filesystem::create_directories(dir + "/frames");
  const cv::Mat top = testImage(spec.height, 7);
  const cv::Mat bottom = testImage(spec.height, 7, 1);
  for (const auto& [name, image] : {std::pair{"top", top}, std::pair{"bottom", bottom}}) {
    cv::Mat bgr;
    cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite(dir + "/frames/" + name + ".png", bgr);
  }
  const int64_t startNs = 5000000000;
  const double periodNs = 1e9 / spec.fps;
  std::mt19937_64 random(42);
  std::normal_distribution<double> jitter(0.0, spec.jitterMs * 1e6);
  nlohmann::json index = {{"format", "rig-recording"},
                          {"version", 1},
                          {"created_by", "rigd tests"},
                          {"control_changes", nlohmann::json::array()}};
  nlohmann::json cameras = nlohmann::json::array();
  for (const char* id : {"top", "bottom"}) {
    cameras.push_back({{"id", id},
                       {"identity",
                        {{"driver", "synthetic"},
                         {"name", std::string("test ") + id},
                         {"serial", std::string("TEST-") + id},
                         {"bus_path", std::string("test-1.") + (id[0] == 't' ? "1" : "2")}}},
                       {"mode",
                        {{"encoding", "png"},
                         {"width", 2 * spec.height},
                         {"height", spec.height},
                         {"fps", spec.fps}}},
                       {"controls",
                        {{"auto_exposure", false},
                         {"exposure_time_100us", 100},
                         {"gain", 0},
                         {"auto_white_balance", false},
                         {"white_balance_kelvin", 5000}}}});
  }
  index["cameras"] = cameras;
  const double offsetNs = spec.bottomOffsetMs.value_or(0) * 1e6;
  struct Entry {
    int64_t t;
    nlohmann::json j;
  };
  std::vector<Entry> frames;
  for (int k = 0; k < spec.frames; ++k) {
    for (int c = 0; c < 2; ++c) {
      const double device = k * periodNs;
      const double rate = c == 0 ? 1.0 : 1.0 + spec.driftPpm * 1e-6;
      const double latency = std::max(0.0, 12e6 + jitter(random));
      const int64_t t =
          startNs +
          static_cast<int64_t>(std::llround((c == 0 ? 0.0 : offsetNs) + device * rate + latency));
      frames.push_back(
          {t,
           {{"camera", c == 0 ? "top" : "bottom"},
            {"sequence", k},
            {"monotonic_ns", t},
            {"device_ns", static_cast<int64_t>(std::llround(device)) + (c + 1) * 1000000000LL},
            {"file", c == 0 ? "frames/top.png" : "frames/bottom.png"},
            {"encoding", "png"}}});
    }
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const Entry& a, const Entry& b) { return a.t < b.t; });
  nlohmann::json list = nlohmann::json::array();
  for (auto& f : frames) list.push_back(f.j);
  index["frames"] = list;
  nlohmann::json buttons = nlohmann::json::array();
  for (double ms : spec.pressesAtMs) {
    const int64_t at = startNs + static_cast<int64_t>(ms * 1e6);
    buttons.push_back({{"kind", "press"}, {"monotonic_ns", at}});
    buttons.push_back({{"kind", "release"}, {"monotonic_ns", at + 150000000}});
  }
  index["button_events"] = buttons;
  std::ofstream(dir + "/index.json") << index.dump(1) << "\n";
  return frames.front().t;
}

daemon::DaemonConfig testConfig(const std::string& root) {
  daemon::DaemonConfig config;
  config.storage = root + "/store";
  config.socket = root + "/store/rigctl.sock";
  std::filesystem::create_directories(config.storage);
  config.processHeight = 64;
  config.model = "none";
  config.threads = 1;
  config.shadingProbeSpacing = 16;
  config.reserveMb = 0;
  config.queueLimit = 8;
  return config;
}

LogCapture::LogCapture() {
  daemon::setDaemonLogSink(
      [this](const std::string& category, drivers::LogLevel, const std::string& text) {
        std::lock_guard<std::mutex> lock(mutex_);
        lines_.push_back(category + ": " + text);
      });
  daemon::routeDriverLog();
}

LogCapture::~LogCapture() {
  daemon::setDaemonLogSink(nullptr);
}

std::vector<std::string> LogCapture::lines() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lines_;
}

bool LogCapture::contains(const std::string& text) const {
  return indexOf(text) >= 0;
}

int LogCapture::indexOf(const std::string& text) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (size_t i = 0; i < lines_.size(); ++i) {
    if (lines_[i].find(text) != std::string::npos) return static_cast<int>(i);
  }
  return -1;
}

std::string rigdBinary() {
  return std::string(RIG_BINARY_DIR) + "/firmware/rigd/rigd";
}
std::string rigctlBinary() {
  return std::string(RIG_BINARY_DIR) + "/firmware/rigd/rigctl";
}

pid_t spawnRigd(const std::vector<std::string>& arguments, const std::string& logFile) {
  const ProgramArgv argv(rigdBinary(), arguments);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (out >= 0) {
      ::dup2(out, 1);
      ::dup2(out, 2);
    }
    execProgram(argv);
    ::_exit(127);
  }
  return pid;
}

long residentKib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

int openFds(pid_t pid) {
  int count = 0;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    ++count;
  }
  return count;
}

std::string readText(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace rig::testing
