// Calibration mode: shots on disk, board check, the solver as a child process, atomic install.
#include "firmware/rigd/calibration_session.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "calibration/rig_calibrator.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"

namespace rig::daemon {

BoardSpec parseBoard(const std::string& corners, double squareM) {
  BoardSpec board;
  const size_t x = corners.find('x');
  if (x == std::string::npos) throw rig::Error("calibration.board: '" + corners + "' is not WxH");
  board.columns = std::stoi(corners.substr(0, x));
  board.rows = std::stoi(corners.substr(x + 1));
  board.squareM = squareM;
  return board;
}

bool boardVisible(const cv::Mat& rgb, const BoardSpec& board) {
  if (rgb.empty()) return false;
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  // The calibration library's detector: pinhole re-projections of each lens, so a board near
  // the rim counts too.
  calibration::BoardSpec spec;
  spec.columns = board.columns;
  spec.rows = board.rows;
  spec.square = board.squareM;
  return calibration::boardVisible(bgr, spec);
}

CalibrationSession::CalibrationSession(std::string folder, BoardSpec board)
    : folder_(std::move(folder)), board_(board) {}

void CalibrationSession::begin() {
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
  std::filesystem::create_directories(folder_, ec);
  if (ec) throw rig::Error(folder_ + ": cannot create the calibration folder: " + ec.message());
  shots_ = 0;
}

int CalibrationSession::addShot(const cv::Mat& topRgb, const cv::Mat& bottomRgb) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%02d.png", shots_);
  writePng(folder_ + "/top" + suffix, topRgb);
  writePng(folder_ + "/bottom" + suffix, bottomRgb);
  return ++shots_;
}

std::string CalibrationSession::solveAndInstall(const std::string& rigBinary,
                                                const std::string& target, double timeoutSeconds,
                                                const std::atomic<bool>* cancel) {
  if (shots_ == 0) throw rig::Error("calibration: no checkerboard pair was captured");
  const std::string fresh = target + ".new";
  std::error_code ec;
  std::filesystem::remove(fresh, ec);
  std::filesystem::create_directories(std::filesystem::path(target).parent_path(), ec);
  char board[32], square[32];
  std::snprintf(board, sizeof board, "%dx%d", board_.columns, board_.rows);
  std::snprintf(square, sizeof square, "%g", board_.squareM);
  const std::string log = folder_ + "/calibrate.log";
  const pid_t child = ::fork();
  if (child < 0) throw rig::Error(std::string("calibration: fork: ") + std::strerror(errno));
  if (child == 0) {
    // The worker that forks blocks the daemon's signals; an exec keeps that mask, and a solver
    // that cannot be sent SIGTERM outlives `systemctl stop`.
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
    if (out >= 0) {
      ::dup2(out, 1);
      ::dup2(out, 2);
    }
    ::execlp(rigBinary.c_str(), rigBinary.c_str(), "calibrate", "--images", folder_.c_str(),
             "--board", board, "--square", square, "--out", fresh.c_str(), "--top-serial",
             topSerial_.c_str(), "--bottom-serial", bottomSerial_.c_str(),
             static_cast<char*>(nullptr));
    static const char kFailed[] = "rigd: cannot run the rig binary (exec failed)\n";
    [[maybe_unused]] const ssize_t written = ::write(2, kFailed, sizeof kFailed - 1);
    ::_exit(127);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeoutSeconds));
  bool timedOut = false;
  bool cancelled = false;
  for (;;) {
    const pid_t done = ::waitpid(child, &status, WNOHANG);
    if (done == child || (done < 0 && errno != EINTR)) break;
    cancelled = cancel && cancel->load();
    // A solver that finished just as the stop came is not thrown away.
    if (cancelled && ::waitpid(child, &status, WNOHANG) == child) {
      cancelled = false;
      break;
    }
    if (cancelled || std::chrono::steady_clock::now() >= deadline) {
      timedOut = !cancelled;
      ::kill(child, SIGTERM);
      bool ended = false;
      for (int i = 0; i < 40 && !ended; ++i) {  // 2 s to end on its own
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        ended = ::waitpid(child, &status, WNOHANG) == child;
      }
      if (!ended) {
        ::kill(child, SIGKILL);  // not reaped yet, so the pid is still the child's
        while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
        }
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (cancelled) {
    std::filesystem::remove(fresh, ec);
    throw rig::Error("calibration stopped unsolved: rigd is stopping (the shots are kept in " +
                     folder_ + ")");
  }
  if (timedOut) {
    std::filesystem::remove(fresh, ec);
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", timeoutSeconds);
    throw rig::Error("calibration refused: " + rigBinary + " calibrate did not finish within " +
                     limit + " s and was stopped");
  }
  std::string lastLine;
  if (FILE* file = std::fopen(log.c_str(), "r")) {
    std::array<char, 512> line{};
    while (std::fgets(line.data(), line.size(), file)) {
      std::string text = line.data();
      while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
      if (!text.empty()) lastLine = text;
    }
    std::fclose(file);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
      !std::filesystem::is_regular_file(fresh, ec)) {
    std::filesystem::remove(fresh, ec);
    throw rig::Error("calibration refused (" + rigBinary + " calibrate exit " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                     "): " + (lastLine.empty() ? "no output" : lastLine));
  }
  if (std::filesystem::is_regular_file(target, ec)) {
    std::filesystem::copy_file(target, target + ".previous",
                               std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) throw rig::Error(target + ": cannot keep the previous calibration: " + ec.message());
  }
  std::filesystem::rename(fresh, target, ec);  // atomic replacement
  if (ec) throw rig::Error(target + ": cannot install the new calibration: " + ec.message());
  return target;
}

std::string findRigBinary() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = exe.parent_path() / "rig";
    if (std::filesystem::is_regular_file(beside, ec)) return beside.string();
    const auto inTree = exe.parent_path() / ".." / ".." / "tools" / "rig" / "rig";  // build tree
    if (std::filesystem::is_regular_file(inTree, ec)) return inTree.lexically_normal().string();
  }
  return "rig";
}

}  // namespace rig::daemon
