// Calibration mode's work: keeping checkerboard pairs, telling whether the board is seen, and
// solving the rig with `rig calibrate` (a child process, so a crash in the solver cannot take
// the daemon down), installing rig.yaml atomically only when the quality gate passes.
#pragma once

#include <atomic>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

namespace rig::daemon {

struct BoardSpec {
  int columns = 9;  // inner corners
  int rows = 6;
  double squareM = 0.04;
};

// "9x6" -> 9 columns, 6 rows.
BoardSpec parseBoard(const std::string& corners, double squareM);

// Whether the whole board is found in at least one lens of an RGB dual-fisheye frame (quick
// check for the LED feedback; calibration/rig_calibrator.h's detector).
bool boardVisible(const cv::Mat& rgb, const BoardSpec& board);

class CalibrationSession {
 public:
  // Shots go to `folder` (created; emptied at begin()).
  CalibrationSession(std::string folder, BoardSpec board);
  void begin();
  // Saves the pair as top_NN.png / bottom_NN.png; returns the shot number.
  int addShot(const cv::Mat& topRgb, const cv::Mat& bottomRgb);
  int shots() const { return shots_; }
  // The cameras' serial numbers, written into rig.yaml so that it is refused for other cameras
  // (empty = unknown, not written).
  void setSerials(std::string top, std::string bottom) {
    topSerial_ = std::move(top);
    bottomSerial_ = std::move(bottom);
  }
  const std::string& folder() const { return folder_; }

  // Runs `rigBinary calibrate --images FOLDER --board WxH --square S --out TARGET.new`; when it
  // succeeds (its quality gate passed) the previous TARGET is kept as TARGET.previous and the
  // new one renamed over TARGET. Throws rig::Error with the solver's last output line. A solver
  // still running after timeoutSeconds is stopped (SIGTERM, then SIGKILL) and refused, so a
  // runaway one cannot keep the rig "solving" for ever. When `cancel` becomes true (rigd is
  // stopping) the solver is stopped the same way and the solve refused; the shots stay.
  std::string solveAndInstall(const std::string& rigBinary, const std::string& target,
                              double timeoutSeconds = 900,
                              const std::atomic<bool>* cancel = nullptr);

 private:
  std::string folder_;
  BoardSpec board_;
  int shots_ = 0;
  std::string topSerial_, bottomSerial_;
};

// The `rig` binary beside the running executable (rigd and rig are installed together), else
// "rig" from PATH.
std::string findRigBinary();

}  // namespace rig::daemon
