// The recording format round trip, synthetic sessions, frame pairing and the replay camera.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>

#include "drivers/fake/fake_clock.h"
#include "drivers/fake/replay_camera.h"
#include "drivers/fake/synthetic_session.h"
#include "drivers/frame_pairing.h"
#include "drivers/log.h"
#include "drivers/recording/recording.h"

namespace rig::drivers {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/rig_recording_test_XXXXXX";
    path_ = mkdtemp(pattern);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string path(const std::string& name = "") const {
    return name.empty() ? path_ : path_ + "/" + name;
  }

 private:
  std::string path_;
};

cv::Mat testImage(int seed) {
  cv::Mat image(64, 128, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uint8_t>(seed), 1, 2);
  return image;
}

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::shared_ptr<Recording> makeSession(const TempDir& dir, SyntheticSessionOptions options,
                                       cv::Mat* top = nullptr, cv::Mat* bottom = nullptr) {
  const cv::Mat t = testImage(1), b = testImage(2);
  if (top) *top = t;
  if (bottom) *bottom = b;
  std::string error;
  EXPECT_EQ(writeSyntheticSession(t, b, options, dir.path("rec"), error), 0) << error;
  auto recording = std::make_shared<Recording>();
  EXPECT_EQ(loadRecording(dir.path("rec"), *recording, error), 0) << error;
  return recording;
}

class QuietLog {
 public:
  QuietLog()
      : previous_(setLogSink([this](LogLevel, const std::string& m) { messages.push_back(m); })) {}
  ~QuietLog() { setLogSink(previous_); }
  std::vector<std::string> messages;

 private:
  LogSink previous_;
};

TEST(Recording, SyntheticSessionRoundTripsWithRealisticTimestamps) {
  TempDir dir;
  SyntheticSessionOptions options;
  options.frames = 12;
  options.fps = 15;
  options.buttonPressAtFrame = 4;
  cv::Mat top, bottom;
  auto recording = makeSession(dir, options, &top, &bottom);
  ASSERT_EQ(recording->cameras.size(), 2u);
  EXPECT_EQ(recording->cameras[0].identity.serial, "SYNTH-TOP");
  EXPECT_EQ(*recording->cameras[0].controls.exposureTime100us, 100);
  const auto topFrames = recording->framesOf("top");
  const auto bottomFrames = recording->framesOf("bottom");
  ASSERT_EQ(topFrames.size(), 12u);
  ASSERT_EQ(bottomFrames.size(), 12u);
  ASSERT_EQ(recording->buttonEvents.size(), 2u);
  EXPECT_EQ(recording->buttonEvents[0].kind, ButtonEvent::Kind::Press);
  const double periodNs = 1e9 / 15;
  std::vector<double> intervals;
  for (size_t i = 1; i < topFrames.size(); ++i) {
    const double interval = double(topFrames[i].monotonicNs - topFrames[i - 1].monotonicNs);
    EXPECT_NEAR(interval, periodNs, 4e6) << "jitter is a few ms at most";
    intervals.push_back(interval);
    EXPECT_EQ(topFrames[i].sequence, topFrames[i - 1].sequence + 1);
    ASSERT_TRUE(topFrames[i].deviceTimestampNs.has_value());
  }
  // Jitter is there: not every interval is exactly the period.
  double spread = 0;
  for (double v : intervals) spread = std::max(spread, std::abs(v - periodNs));
  EXPECT_GT(spread, 1e4);
  for (size_t i = 0; i < topFrames.size(); ++i) {
    EXPECT_LE(std::llabs(bottomFrames[i].monotonicNs - topFrames[i].monotonicNs),
              periodNs * 0.5 + 4e6);
  }
  std::vector<uint8_t> bytes;
  std::string error;
  ASSERT_EQ(readRecordedFrame(*recording, topFrames[3], bytes, error), 0) << error;
  EXPECT_TRUE(sameImage(decodeImageBytes(bytes), top));
  ASSERT_EQ(readRecordedFrame(*recording, bottomFrames[5], bytes, error), 0) << error;
  EXPECT_TRUE(sameImage(decodeImageBytes(bytes), bottom));
}

TEST(Recording, RefusesToOverwriteAndReportsBadIndexes) {
  TempDir dir;
  auto recording = makeSession(dir, {});
  std::string error;
  RecordingWriter writer;
  EXPECT_EQ(writer.create(dir.path("rec"), error), -EEXIST);
  EXPECT_NE(error.find("already holds a recording"), std::string::npos);

  Recording loaded;
  EXPECT_EQ(loadRecording(dir.path("nothing"), loaded, error), -ENOENT);
  EXPECT_NE(error.find("nothing/index.json"), std::string::npos) << error;

  // A future version is refused by name.
  const std::string indexPath = dir.path("rec/index.json");
  std::ifstream in(indexPath);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string original = text;
  text.replace(text.find("\"version\": 1"), 12, "\"version\": 9");
  std::ofstream(indexPath) << text;
  EXPECT_EQ(loadRecording(dir.path("rec"), loaded, error), -EINVAL);
  EXPECT_NE(error.find("version 9"), std::string::npos) << error;

  std::ofstream(indexPath) << original;
  fs::remove(dir.path("rec/" + recording->frames[2].file));
  EXPECT_EQ(loadRecording(dir.path("rec"), loaded, error), -EINVAL);
  EXPECT_NE(error.find(recording->frames[2].file), std::string::npos) << error;
  EXPECT_NE(error.find("frames[2]"), std::string::npos) << error;

  std::ofstream(indexPath) << "{ not json";
  EXPECT_EQ(loadRecording(dir.path("rec"), loaded, error), -EINVAL);
  EXPECT_NE(error.find("not valid JSON"), std::string::npos);
}

TEST(FramePairing, PairsMutualNearestWithinTheSkewLimit) {
  const std::vector<int64_t> top = {0, 100, 200, 300};
  const std::vector<int64_t> bottom = {10, 95, 260, 410};
  const auto pairs = pairFrames(top, bottom, 30);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].top, 0u);
  EXPECT_EQ(pairs[0].bottom, 0u);
  EXPECT_EQ(pairs[0].skewNs, 10);
  EXPECT_EQ(pairs[1].top, 1u);
  EXPECT_EQ(pairs[1].bottom, 1u);
  EXPECT_EQ(pairs[1].skewNs, -5);
  EXPECT_TRUE(pairFrames(top, {}, 30).empty());
}

TEST(ReplayCamera, PlaysEveryFrameAsFastAsPossible) {
  TempDir dir;
  SyntheticSessionOptions options;
  options.frames = 5;
  cv::Mat top;
  auto recording = makeSession(dir, options, &top);
  FakeClock clock;
  ReplayCamera camera(recording, "top", ReplayTiming::AsFastAsPossible, {}, clock);
  EXPECT_EQ(camera.identity().serial, "SYNTH-TOP");
  ASSERT_EQ(camera.open(), 0);
  ASSERT_EQ(camera.modes().size(), 1u);
  EXPECT_EQ(camera.modes()[0].width, 128);
  ASSERT_EQ(camera.configure(camera.modes()[0]), 0);
  ASSERT_EQ(camera.start(), 0);
  const auto recorded = recording->framesOf("top");
  Frame frame;
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(camera.nextFrame(frame, 100), 0);
    EXPECT_EQ(frame.sequence, uint64_t(i));
    EXPECT_EQ(frame.monotonicNs, recorded[i].monotonicNs);
    EXPECT_TRUE(sameImage(frame.image, top));
  }
  const int64_t before = clock.nowNs();
  EXPECT_EQ(camera.nextFrame(frame, 100), -EAGAIN);
  EXPECT_EQ(clock.nowNs() - before, 100000000) << "waits out the timeout at the end";
  EXPECT_TRUE(camera.finished());
}

// Bracketing replays through manual exposures: 4x the recorded exposure brightens the frame
// (more in the shadows than where it clips), 1/4 darkens it, the recorded one leaves it as it
// was, and a camera that ignores the control sends the recorded picture whatever is set.
TEST(ReplayCamera, ManualExposureChangesThePictureByItsRatio) {
  TempDir dir;
  SyntheticSessionOptions options;
  options.frames = 4;
  cv::Mat top;
  auto recording = makeSession(dir, options, &top);
  const int recorded = recording->camera("top")->controls.exposureTime100us.value_or(0);
  ASSERT_GT(recorded, 0);
  ASSERT_FALSE(recording->camera("top")->controls.autoExposure.value_or(true));
  auto meanAt = [&](int exposure, bool ignores) {
    FakeClock clock;
    ReplayFaults faults;
    faults.ignoresExposure = ignores;
    ReplayCamera camera(recording, "top", ReplayTiming::AsFastAsPossible, faults, clock);
    EXPECT_EQ(camera.open(), 0);
    EXPECT_EQ(camera.configure(camera.modes()[0]), 0);
    EXPECT_EQ(camera.start(), 0);
    CameraControls controls;
    controls.autoExposure = false;
    controls.exposureTime100us = exposure;
    EXPECT_EQ(camera.setControls(controls), 0);
    Frame frame;
    // The frame being exposed when the control changed keeps the old exposure, as on a UVC
    // camera; the change shows from the one after.
    EXPECT_EQ(camera.nextFrame(frame, 100), 0);
    EXPECT_TRUE(sameImage(frame.image, top)) << "the change showed a frame early";
    EXPECT_EQ(camera.nextFrame(frame, 100), 0);
    // The bytes a capture stores say the same as the decoded image.
    EXPECT_TRUE(sameImage(decodeImageBytes(frame.encoded), frame.image));
    return std::make_pair(cv::mean(frame.image)[0], sameImage(frame.image, top));
  };
  const double original = cv::mean(top)[0];
  EXPECT_TRUE(meanAt(recorded, false).second);
  const auto [brighter, brighterSame] = meanAt(4 * recorded, false);
  const auto [darker, darkerSame] = meanAt(recorded / 4, false);
  EXPECT_FALSE(brighterSame);
  EXPECT_GT(brighter, original + 20) << brighter << " vs " << original;
  EXPECT_LT(darker, original - 20) << darker << " vs " << original;
  EXPECT_TRUE(meanAt(4 * recorded, true).second);
}

TEST(ReplayCamera, OriginalTimingReleasesFramesAtTheirRecordedOffsets) {
  TempDir dir;
  SyntheticSessionOptions options;
  options.frames = 4;
  auto recording = makeSession(dir, options);
  FakeClock clock(77000000000);
  ReplayCamera top(recording, "top", ReplayTiming::Original, {}, clock);
  ReplayCamera bottom(recording, "bottom", ReplayTiming::Original, {}, clock);
  ASSERT_EQ(top.open(), 0);
  ASSERT_EQ(bottom.open(), 0);
  const int64_t startClock = clock.nowNs();
  ASSERT_EQ(top.start(), 0);
  ASSERT_EQ(bottom.start(), 0);
  Frame frame;
  for (int i = 0; i < 4; ++i) {
    for (ReplayCamera* camera : {&top, &bottom}) {
      const int status = camera->nextFrame(frame, 1000);
      ASSERT_EQ(status, 0);
      // The clock was advanced to the frame's due time at least; cameras are paced together.
      EXPECT_GE(clock.nowNs() - startClock, frame.monotonicNs - recording->startNs());
    }
  }
  // A timeout shorter than the gap to the next frame gives -EAGAIN and no frame.
  TempDir dir2;
  options.fps = 2;
  auto slow = makeSession(dir2, options);
  ReplayCamera slowCamera(slow, "top", ReplayTiming::Original, {}, clock);
  ASSERT_EQ(slowCamera.open(), 0);
  ASSERT_EQ(slowCamera.start(), 0);
  ASSERT_EQ(slowCamera.nextFrame(frame, 1000), 0);
  EXPECT_EQ(slowCamera.nextFrame(frame, 100), -EAGAIN);
  EXPECT_EQ(slowCamera.nextFrame(frame, 1000), 0);
  EXPECT_EQ(frame.sequence, 1u);
}

TEST(ReplayCamera, DroppedAndCorruptFramesAreReported) {
  TempDir dir;
  SyntheticSessionOptions options;
  options.frames = 6;
  auto recording = makeSession(dir, options);
  ReplayFaults faults;
  faults.dropSequences = {1, 2};
  faults.corruptSequences = {4};
  FakeClock clock;
  ReplayCamera camera(recording, "bottom", ReplayTiming::AsFastAsPossible, faults, clock);
  ASSERT_EQ(camera.open(), 0);
  ASSERT_EQ(camera.start(), 0);
  Frame frame;
  ASSERT_EQ(camera.nextFrame(frame, 10), 0);
  EXPECT_EQ(frame.sequence, 0u);
  ASSERT_EQ(camera.nextFrame(frame, 10), 0);
  EXPECT_EQ(frame.sequence, 3u);
  CameraEvent event;
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::FramesDropped);
  EXPECT_EQ(event.count, 2u);
  EXPECT_EQ(camera.nextFrame(frame, 10), -EBADMSG);
  EXPECT_EQ(frame.sequence, 4u);
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::CorruptFrame);
  ASSERT_EQ(camera.nextFrame(frame, 10), 0) << "the stream goes on after a corrupt frame";
  EXPECT_EQ(frame.sequence, 5u);
  EXPECT_FALSE(frame.image.empty());
}

TEST(ReplayCamera, UnplugMidStreamIsACleanErrorAndReplugRecovers) {
  TempDir dir;
  SyntheticSessionOptions options;
  options.frames = 30;
  options.fps = 10;
  auto recording = makeSession(dir, options);
  ReplayFaults faults;
  faults.unplugAtSequence = 3;
  faults.replugAfterNs = 450000000;
  FakeClock clock;
  ReplayCamera camera(recording, "top", ReplayTiming::Original, faults, clock);
  ASSERT_EQ(camera.open(), 0);
  ASSERT_EQ(camera.start(), 0);
  Frame frame;
  for (int i = 0; i < 3; ++i) ASSERT_EQ(camera.nextFrame(frame, 1000), 0);
  EXPECT_EQ(camera.nextFrame(frame, 1000), -ENODEV);
  EXPECT_EQ(camera.nextFrame(frame, 1000), -ENODEV) << "stays gone";
  CameraEvent event;
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::Unplugged);
  camera.close();
  EXPECT_EQ(camera.open(), -ENODEV);
  clock.advanceNs(200000000);
  EXPECT_EQ(camera.open(), -ENODEV);
  clock.advanceNs(300000000);
  ASSERT_EQ(camera.open(), 0);
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::Replugged);
  ASSERT_EQ(camera.start(), 0);
  ASSERT_EQ(camera.nextFrame(frame, 1000), 0);
  // About 0.5 s at 10 fps went by while it was away: those frames are lost.
  EXPECT_GE(frame.sequence, 8u);
  EXPECT_LE(frame.sequence, 9u);
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::FramesDropped);
}

}  // namespace
}  // namespace rig::drivers
