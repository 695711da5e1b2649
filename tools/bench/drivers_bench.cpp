// Driver hot paths: the Gear 360 stream demuxer, and a V4L2 frame (dequeue, decode, requeue)
// for MJPEG and YUYV at the Gear 360's 1920x960, through the fake kernel.
#include <benchmark/benchmark.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "drivers/fake/fake_clock.h"
#include "drivers/fake/fake_v4l2.h"
#include "drivers/gear360/chunk_demuxer.h"
#include "drivers/gear360/hevc_decoder.h"
#include "drivers/v4l2/v4l2_camera.h"
#include "tests/drivers/hevc_test_clip.h"

namespace {

using namespace rig::drivers;

// A stream of 200 KiB video chunks (a 1920x960 HEVC frame is of that order) read in 64 KiB
// transfers.
void BM_ChunkDemuxer(benchmark::State& state) {
  std::vector<uint8_t> stream;
  std::mt19937 random(1);
  for (int i = 0; i < 16; ++i) {
    const uint32_t size = 200 * 1024 + 8;
    const char tag[] = "00VD";
    stream.insert(stream.end(), tag, tag + 4);
    for (int shift = 24; shift >= 0; shift -= 8) stream.push_back(uint8_t(size >> shift));
    for (uint32_t k = 0; k < size; ++k) stream.push_back(uint8_t(random()));
  }
  const size_t transfer = 64 * 1024;
  std::vector<StreamChunk> out;
  for (auto _ : state) {
    ChunkDemuxer demuxer;
    out.clear();
    for (size_t p = 0; p < stream.size(); p += transfer) {
      demuxer.feed(stream.data() + p, std::min(transfer, stream.size() - p), out);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(stream.size()));
}
BENCHMARK(BM_ChunkDemuxer)->Unit(benchmark::kMillisecond);

void BM_V4l2Frame(benchmark::State& state) {
  const FrameEncoding encoding = state.range(0) ? FrameEncoding::Yuyv : FrameEncoding::Mjpeg;
  FakeClock clock;
  FakeV4l2System system(clock);
  FakeV4l2DeviceConfig config;
  config.modes = {{encoding, 1920, 960, {30}}};
  cv::Mat scene(960, 1920, CV_8UC3);
  cv::randu(scene, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(scene, scene, cv::Size(9, 9), 3);  // compressible, like a picture
  config.sceneRgb = scene;
  system.addDevice("/dev/video0", config);
  V4l2Camera camera("/dev/video0", system, clock);
  camera.open();
  camera.configure({encoding, 1920, 960, 30});
  camera.start();
  Frame frame;
  for (auto _ : state) {
    // The fake renders and encodes each frame too; time only dequeue + decode + requeue.
    state.PauseTiming();
    clock.advanceNs(33333334);
    system.produceFrames("/dev/video0");
    state.ResumeTiming();
    if (camera.nextFrame(frame, 100) != 0) state.SkipWithError("no frame");
  }
  state.SetLabel(encoding == FrameEncoding::Yuyv ? "yuyv 1920x960" : "mjpeg 1920x960");
}
BENCHMARK(BM_V4l2Frame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Software (or V4L2 M2M) HEVC decoding plus conversion to RGB of one 1920x960 frame, the
// Gear 360's 30 fps profile; the clip is encoded with libx265 before timing.
void BM_HevcDecode(benchmark::State& state) {
  static const auto packets = testing::encodeHevcClip(8, 1920, 960);
  if (packets.empty()) {
    state.SkipWithError("no libx265 encoder for the clip");
    return;
  }
  int error = 0;
  std::string chosen;
  size_t next = 0;
  std::unique_ptr<VideoDecoder> decoder;
  std::vector<cv::Mat> pictures;
  for (auto _ : state) {
    if (next == 0) {
      // Restart at the key frame with a fresh decoder (outside the timing).
      state.PauseTiming();
      decoder = makeHevcDecoder(error, &chosen);
      state.ResumeTiming();
    }
    pictures.clear();
    decoder->decode(packets[next].data(), packets[next].size(), pictures);
    benchmark::DoNotOptimize(pictures.data());
    next = (next + 1) % packets.size();
  }
  state.SetLabel(chosen + " 1920x960");
}
BENCHMARK(BM_HevcDecode)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
