// Reading and writing images: OpenEXR float maps, 8-bit PNG.
#include "pipeline/core/image_io.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"

namespace rig {

namespace {

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

const char* const kRgbNames[3] = {"R", "G", "B"};

}  // namespace

void writeExr(const std::string& path, const cv::Mat& image, ExrCompression compression) {
  if (image.empty() || image.depth() != CV_32F ||
      (image.channels() != 1 && image.channels() != 3)) {
    throw Error(path + ": only 1- or 3-channel float images can be written as EXR");
  }
  const cv::Mat src = image.isContinuous() ? image : image.clone();
  const int channels = src.channels();
  writeAtomically(path, [&](const std::string& tempPath) {
    try {
      Imf::Header header(src.cols, src.rows);
      header.compression() =
          compression == ExrCompression::None ? Imf::NO_COMPRESSION : Imf::ZIP_COMPRESSION;
      Imf::FrameBuffer frame;
      char* base = const_cast<char*>(reinterpret_cast<const char*>(src.ptr<float>()));
      const size_t xStride = sizeof(float) * channels;
      const size_t yStride = xStride * src.cols;
      for (int c = 0; c < channels; ++c) {
        const char* name = channels == 1 ? "Y" : kRgbNames[c];
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        frame.insert(name, Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride));
      }
      Imf::OutputFile file(tempPath.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(src.rows);
    } catch (const std::exception& e) {
      throw Error(path + ": cannot write EXR (" + e.what() + ")");
    }
  });
}

cv::Mat readExr(const std::string& path) {
  requireReadableFile(path);
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const int width = window.max.x - window.min.x + 1;
    const int height = window.max.y - window.min.y + 1;
    const Imf::ChannelList& list = file.header().channels();
    std::vector<std::string> names;
    if (list.findChannel("R") && list.findChannel("G") && list.findChannel("B")) {
      names = {"R", "G", "B"};
    } else if (list.findChannel("Y")) {
      names = {"Y"};
    } else {
      throw Error(path + ": EXR has neither a Y channel nor R, G, B channels");
    }
    const int channels = static_cast<int>(names.size());
    cv::Mat image(height, width, CV_MAKETYPE(CV_32F, channels));
    Imf::FrameBuffer frame;
    const size_t xStride = sizeof(float) * channels;
    const size_t yStride = xStride * width;
    // OpenEXR addresses the buffer by absolute data-window coordinates.
    char* origin = reinterpret_cast<char*>(image.ptr<float>()) -
                   static_cast<ptrdiff_t>(window.min.x) * xStride -
                   static_cast<ptrdiff_t>(window.min.y) * yStride;
    for (int c = 0; c < channels; ++c) {
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, origin + c * sizeof(float), xStride, yStride));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    return image;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable EXR file (" + e.what() + ")");
  }
}

void writePng(const std::string& path, const cv::Mat& image) {
  // OpenCV picks the format by the extension: without ".png" it fails with a multi-line
  // exception, or with ".jpg" silently writes a JPEG.
  if (extensionOf(path) != ".png") throw Error(path + ": a PNG file's name must end in .png");
  if (image.empty() || image.depth() != CV_8U) {
    throw Error(path + ": only 8-bit images can be written as PNG");
  }
  cv::Mat bgr;
  if (image.channels() == 3) {
    cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_RGBA2BGRA);
  } else {
    bgr = image;
  }
  writeAtomically(path, [&](const std::string& tempPath) {
    bool ok = false;
    try {
      ok = cv::imwrite(tempPath, bgr);
    } catch (const cv::Exception& e) {
      throw Error(path + ": cannot write PNG (" + e.what() + ")");
    }
    if (!ok) throw Error(path + ": cannot write PNG");
  });
}

namespace {

// The first bytes of a PNG or a JPEG (the camera's own stills). cv::imread decodes far more
// (EXR, TIFF, PPM, ...), and an EXR read this way is silently tone-mapped into garbage 8-bit.
bool isPngOrJpeg(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() == 8 && std::equal(head, head + 8, png)) return true;
  return in.gcount() >= 3 && head[0] == 0xff && head[1] == 0xd8 && head[2] == 0xff;
}

bool hasPngSignature(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return in.gcount() == 8 && std::equal(head, head + 8, png);
}

// Walks a PNG's chunks (length, type, data, CRC) up to IEND without decoding them. libpng prints
// its own "Read Error" line before failing on a truncated file; this refuses it first, with one
// message naming the file.
void requireCompletePng(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  std::streamoff at = 8;  // past the signature
  bool first = true;
  while (true) {
    unsigned char header[8] = {};
    in.seekg(at);
    in.read(reinterpret_cast<char*>(header), sizeof header);
    if (in.gcount() != 8) throw Error(path + ": truncated PNG (it ends before its IEND chunk)");
    const uint32_t length = (uint32_t(header[0]) << 24) | (uint32_t(header[1]) << 16) |
                            (uint32_t(header[2]) << 8) | uint32_t(header[3]);
    const std::string type(reinterpret_cast<const char*>(header + 4), 4);
    if (first && type != "IHDR") throw Error(path + ": damaged PNG (its first chunk is not IHDR)");
    if (length > 0x7fffffffu) throw Error(path + ": damaged PNG (a chunk length over 2^31)");
    at += 12 + static_cast<std::streamoff>(length);  // length, type, data, CRC
    if (at > size) throw Error(path + ": truncated PNG (its " + type + " chunk is cut off)");
    if (type == "IEND") return;
    first = false;
  }
}

}  // namespace

cv::Mat readPng(const std::string& path, bool grey) {
  requireReadableFile(path);
  if (!isPngOrJpeg(path)) throw Error(path + ": not a PNG or JPEG image");
  if (hasPngSignature(path)) requireCompletePng(path);
  cv::Mat raw = cv::imread(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (raw.empty()) throw Error(path + ": not a readable image file");
  if (grey) return raw;
  cv::Mat rgb;
  cv::cvtColor(raw, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat readLinearRgb(const std::string& path) {
  if (extensionOf(path) == ".exr") {
    cv::Mat image = readExr(path);
    if (image.channels() != 3) throw Error(path + ": expected an RGB EXR, found one channel");
    return image;
  }
  return srgbToLinear(readPng(path));
}

void writeImage(const std::string& path, const cv::Mat& image) {
  const std::string ext = extensionOf(path);
  if (ext == ".exr") {
    writeExr(path, image);
  } else if (ext == ".png") {
    writePng(path, image.depth() == CV_8U ? image : linearToSrgb8(image));
  } else {
    throw Error(path + ": unknown image extension (use .exr or .png)");
  }
}

}  // namespace rig
