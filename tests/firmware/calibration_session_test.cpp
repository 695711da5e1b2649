// Tests of the calibration session's solver run: a runaway solver is stopped and refused.
#include "firmware/rigd/calibration_session.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "pipeline/core/error.h"

namespace rig::daemon {
namespace {

namespace fs = std::filesystem;

class CalibrationSolve : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("rig_calibration_session_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  // A stand-in for the rig binary: a shell script with `body`.
  std::string solver(const std::string& body) {
    const fs::path path = root_ / "fake-rig";
    std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(path, fs::perms::owner_all);
    return path.string();
  }
  fs::path root_;
};

// The daemon's worker blocks SIGTERM; the solver must not inherit that, and one that never
// ends is stopped at the deadline and refused, leaving nothing installed.
TEST_F(CalibrationSolve, ARunawaySolverIsStoppedAtTheDeadline) {
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  sigset_t before;
  ASSERT_EQ(pthread_sigmask(SIG_BLOCK, &term, &before), 0);  // as rigd's capture worker does
  CalibrationSession session((root_ / "shots").string(), BoardSpec{});
  session.begin();
  session.addShot(cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(90)),
                  cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(90)));
  const std::string target = (root_ / "etc" / "rig.yaml").string();
  const auto start = std::chrono::steady_clock::now();
  try {
    session.solveAndInstall(solver("echo solving; exec sleep 60"), target, 1.0);
    FAIL() << "a solver that never ends was accepted";
  } catch (const rig::Error& error) {
    EXPECT_NE(std::string(error.what()).find("did not finish within 1 s"), std::string::npos)
        << error.what();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // SIGTERM ends it at once (not the 2 s grace and SIGKILL): the mask was not inherited.
  EXPECT_LT(seconds, 2.5);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(target + ".new"));
  pthread_sigmask(SIG_SETMASK, &before, nullptr);
}

// rigd stopping (SIGTERM, `systemctl stop`) during a solve stops the solver at once instead of
// waiting up to the 15-minute limit; the solve is refused, the shots stay for a later solve.
TEST_F(CalibrationSolve, StoppingTheDaemonStopsTheSolverAndKeepsTheShots) {
  CalibrationSession session((root_ / "shots").string(), BoardSpec{});
  session.begin();
  session.addShot(cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(90)),
                  cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(90)));
  const std::string target = (root_ / "etc" / "rig.yaml").string();
  std::atomic<bool> stopping{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stopping = true;
  });
  const auto start = std::chrono::steady_clock::now();
  try {
    // A solver that ignores SIGTERM: the stop has to end it with SIGKILL after the grace.
    session.solveAndInstall(solver("trap '' TERM; echo solving; while :; do sleep 0.1; done"),
                            target, 900.0, &stopping);
    FAIL() << "a stopped solve was accepted";
  } catch (const rig::Error& error) {
    EXPECT_NE(std::string(error.what()).find("stopped unsolved"), std::string::npos)
        << error.what();
  }
  stopper.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(seconds, 2.0) << "SIGTERM was ignored, so the 2 s grace passed";
  EXPECT_LT(seconds, 4.0);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(target + ".new"));
  EXPECT_TRUE(fs::exists(root_ / "shots" / "top_00.png"));
  EXPECT_TRUE(fs::exists(root_ / "shots" / "bottom_00.png"));
}

TEST_F(CalibrationSolve, ASolverThatFailsIsRefusedWithItsLastLine) {
  CalibrationSession session((root_ / "shots").string(), BoardSpec{});
  session.begin();
  session.addShot(cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(90)),
                  cv::Mat(8, 16, CV_8UC3, cv::Scalar::all(90)));
  try {
    session.solveAndInstall(solver("echo 'rig calibrate: no board found'; exit 1"),
                            (root_ / "rig.yaml").string(), 30.0);
    FAIL();
  } catch (const rig::Error& error) {
    EXPECT_NE(std::string(error.what()).find("exit 1): rig calibrate: no board found"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace rig::daemon
