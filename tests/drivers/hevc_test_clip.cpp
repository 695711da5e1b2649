// The HEVC test clip: a moving gradient with a bright square, encoded with libx265.
#include "tests/drivers/hevc_test_clip.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIG_TEST_CLIP_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(RIG_TEST_CLIP_ASAN)
// libx265 3.5 leaks a few KiB per encoder it opens (FrameFilter::init); that is its bug, not
// ours, and only the test clip uses the encoder.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libx265.so\n";
}
#endif

namespace rig::drivers::testing {

cv::Mat testPicture(int k, int width, int height) {
  cv::Mat picture(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      picture.at<cv::Vec3b>(y, x) =
          cv::Vec3b(uint8_t((x * 2 + k * 8) & 255), uint8_t(y * 3), uint8_t(128 + ((x + y) & 63)));
    }
  }
  const int left = (k * 6) % (width - 16);
  picture(cv::Rect(left, height / 4, 16, 16)).setTo(cv::Scalar(250, 250, 250));
  return picture;
}

std::vector<std::vector<uint8_t>> encodeHevcClip(int frames, int width, int height) {
  std::vector<std::vector<uint8_t>> packets;
  av_log_set_level(AV_LOG_QUIET);
  const AVCodec* codec = avcodec_find_encoder_by_name("libx265");
  if (!codec) return packets;
  AVCodecContext* context = avcodec_alloc_context3(codec);
  context->width = width;
  context->height = height;
  context->pix_fmt = AV_PIX_FMT_YUV420P;
  context->time_base = {1, 30};
  context->framerate = {30, 1};
  context->gop_size = frames;
  context->max_b_frames = 0;
  av_opt_set(context->priv_data, "preset", "ultrafast", 0);
  av_opt_set(context->priv_data, "tune", "zerolatency", 0);
  av_opt_set(context->priv_data, "x265-params", "log-level=none:repeat-headers=1", 0);
  if (avcodec_open2(context, codec, nullptr) < 0) {
    avcodec_free_context(&context);
    return packets;
  }
  AVFrame* frame = av_frame_alloc();
  frame->format = AV_PIX_FMT_YUV420P;
  frame->width = width;
  frame->height = height;
  av_frame_get_buffer(frame, 0);
  AVPacket* packet = av_packet_alloc();
  SwsContext* scale = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height,
                                     AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  auto drain = [&] {
    while (avcodec_receive_packet(context, packet) == 0) {
      packets.emplace_back(packet->data, packet->data + packet->size);
      av_packet_unref(packet);
    }
  };
  for (int k = 0; k < frames; ++k) {
    const cv::Mat rgb = testPicture(k, width, height);
    av_frame_make_writable(frame);
    const uint8_t* source[1] = {rgb.data};
    const int stride[1] = {static_cast<int>(rgb.step)};
    sws_scale(scale, source, stride, 0, height, frame->data, frame->linesize);
    frame->pts = k;
    avcodec_send_frame(context, frame);
    drain();
  }
  avcodec_send_frame(context, nullptr);
  drain();
  sws_freeContext(scale);
  av_packet_free(&packet);
  av_frame_free(&frame);
  avcodec_free_context(&context);
  return packets;
}

}  // namespace rig::drivers::testing
