// LibavHevcDecoder: send_packet / receive_frame, then swscale to RGB24.
#include "drivers/gear360/hevc_decoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

#include <cerrno>
#include <cstring>

#include "drivers/c_handle.h"
#include "drivers/log.h"

namespace rig::drivers {
namespace {

// libav's free functions take a pointer to the pointer; adapt them to the one deleter template.
void freeCodecContext(AVCodecContext* context) {
  avcodec_free_context(&context);
}
void freeFrame(AVFrame* frame) {
  av_frame_free(&frame);
}
void freePacket(AVPacket* packet) {
  av_packet_free(&packet);
}

using CodecContext = CHandle<AVCodecContext, freeCodecContext>;
using FramePtr = CHandle<AVFrame, freeFrame>;
using PacketPtr = CHandle<AVPacket, freePacket>;
using ScaleContext = CHandle<SwsContext, sws_freeContext>;

int errnoFromAv(int error) {
  return error < 0 && error > -4096 ? error : -EIO;
}

class LibavHevcDecoder final : public VideoDecoder {
 public:
  LibavHevcDecoder(CodecContext context, FramePtr frame, PacketPtr packet)
      : context_(std::move(context)), frame_(std::move(frame)), packet_(std::move(packet)) {}

  int decode(const uint8_t* data, size_t size, std::vector<cv::Mat>& pictures) override {
    // libavcodec reads a little past the end: give it a padded copy.
    padded_.assign(data, data + size);
    padded_.resize(size + AV_INPUT_BUFFER_PADDING_SIZE, 0);
    int result = send(size);
    if (result == AVERROR(EAGAIN)) {
      // The decoder's output is full: it must be read before this packet is taken, and the
      // packet sent again (dropping it would corrupt the stream until the next keyframe).
      if (const int e = drain(pictures)) return e;
      result = send(size);
    }
    if (result < 0) return -EBADMSG;
    return drain(pictures);
  }

 private:
  int send(size_t size) {
    packet_->data = padded_.data();
    packet_->size = static_cast<int>(size);
    const int result = avcodec_send_packet(context_.get(), packet_.get());
    packet_->data = nullptr;
    packet_->size = 0;
    return result;
  }

  // Every picture the decoder has ready; 0 once it wants more input.
  int drain(std::vector<cv::Mat>& pictures) {
    int result = 0;
    for (;;) {
      result = avcodec_receive_frame(context_.get(), frame_.get());
      if (result == AVERROR(EAGAIN) || result == AVERROR_EOF) return 0;
      if (result < 0) return -EBADMSG;
      cv::Mat rgb(frame_->height, frame_->width, CV_8UC3);
      scale_.reset(sws_getCachedContext(scale_.release(), frame_->width, frame_->height,
                                        static_cast<AVPixelFormat>(frame_->format), frame_->width,
                                        frame_->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr,
                                        nullptr, nullptr));
      if (!scale_) return -EBADMSG;
      uint8_t* planes[1] = {rgb.data};
      int strides[1] = {static_cast<int>(rgb.step)};
      sws_scale(scale_.get(), frame_->data, frame_->linesize, 0, frame_->height, planes, strides);
      pictures.push_back(rgb);
      av_frame_unref(frame_.get());
    }
  }

  CodecContext context_;
  FramePtr frame_;
  PacketPtr packet_;
  ScaleContext scale_;
  std::vector<uint8_t> padded_;
};

std::unique_ptr<VideoDecoder> open(const AVCodec* codec, int& error) {
  CodecContext context(avcodec_alloc_context3(codec));
  FramePtr frame(av_frame_alloc());
  PacketPtr packet(av_packet_alloc());
  if (!context || !frame || !packet) {
    error = -ENOMEM;
    return nullptr;
  }
  // Slice threads only: frame threads would delay every picture by a frame per thread.
  context->thread_type = FF_THREAD_SLICE;
  const int result = avcodec_open2(context.get(), codec, nullptr);
  if (result < 0) {
    error = errnoFromAv(result);
    return nullptr;
  }
  error = 0;
  return std::make_unique<LibavHevcDecoder>(std::move(context), std::move(frame),
                                            std::move(packet));
}

}  // namespace

std::unique_ptr<VideoDecoder> makeHevcDecoder(int& error, std::string* chosen) {
  av_log_set_level(AV_LOG_QUIET);
  // The memory-to-memory decoder needs a /dev/video* decoder node; without one it fails to
  // open and the software decoder is used.
  if (const AVCodec* hardware = avcodec_find_decoder_by_name("hevc_v4l2m2m")) {
    if (auto decoder = open(hardware, error)) {
      if (chosen) *chosen = "hevc_v4l2m2m";
      return decoder;
    }
  }
  const AVCodec* software = avcodec_find_decoder(AV_CODEC_ID_HEVC);
  if (!software) {
    error = -ENOENT;
    logError("hevc: libavcodec has no HEVC decoder");
    return nullptr;
  }
  auto decoder = open(software, error);
  if (!decoder) {
    logError(errorText("hevc: cannot open the software decoder", error));
    return nullptr;
  }
  if (chosen) *chosen = "hevc";
  return decoder;
}

}  // namespace rig::drivers
