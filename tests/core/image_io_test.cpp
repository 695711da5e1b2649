// Tests of EXR, PNG and PLY I/O, and of atomic writes.
#include "pipeline/core/image_io.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/ply.h"

namespace rig {
namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("rig_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

bool bitEqual(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r)
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize())) return false;
  return true;
}

TEST_F(ImageIo, ExrRoundTripIsBitExact) {
  for (int channels : {1, 3}) {
    cv::Mat image(37, 74, CV_MAKETYPE(CV_32F, channels));
    cv::randn(image, 0, 1000);
    image.at<float>(0, 0) = 1e-30f;
    image.at<float>(1, 0) = -0.f;
    const std::string file = path("map" + std::to_string(channels) + ".exr");
    writeExr(file, image);
    const cv::Mat back = readExr(file);
    EXPECT_TRUE(bitEqual(image, back)) << channels;
  }
}

TEST_F(ImageIo, UncompressedExrRoundTripsAndHoldsEveryFloat) {
  cv::Mat image(37, 74, CV_32FC3);
  cv::randu(image, -2.0, 5.0);
  const cv::Mat flat(37, 74, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5));
  writeExr(path("raw.exr"), image, ExrCompression::None);
  writeExr(path("flat-raw.exr"), flat, ExrCompression::None);
  writeExr(path("flat-zip.exr"), flat, ExrCompression::Zip);
  EXPECT_TRUE(bitEqual(image, readExr(path("raw.exr"))));
  // Without compression a constant image takes as much room as any other; ZIP shrinks it.
  const auto size = [&](const char* name) { return std::filesystem::file_size(path(name)); };
  EXPECT_GT(size("flat-raw.exr"), image.total() * 3 * sizeof(float));
  EXPECT_LT(size("flat-zip.exr") * 10, size("flat-raw.exr"));
}

TEST_F(ImageIo, ExrKeepsRgbOrder) {
  cv::Mat image(2, 4, CV_32FC3, cv::Scalar(1, 2, 3));
  writeExr(path("rgb.exr"), image);
  EXPECT_EQ(readExr(path("rgb.exr")).at<cv::Vec3f>(1, 1), cv::Vec3f(1, 2, 3));
}

TEST_F(ImageIo, PngRoundTripIsExactAndRgb) {
  cv::Mat image(20, 40, CV_8UC3);
  cv::randu(image, 0, 256);
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(255, 0, 0);  // pure red in RGB order
  writePng(path("a.png"), image);
  const cv::Mat back = readPng(path("a.png"));
  EXPECT_TRUE(bitEqual(image, back));
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
}

// An EXR (or any other format OpenCV happens to decode) passed where a PNG is expected is
// refused by name, not tone-mapped into a garbage 8-bit picture; JPEG stills are read.
TEST_F(ImageIo, EightBitReadsTakePngAndJpegOnly) {
  cv::Mat linear(8, 16, CV_32FC3, cv::Scalar(0.2, 0.4, 0.8));
  writeExr(path("a.exr"), linear);
  try {
    readPng(path("a.exr"));
    FAIL() << "an EXR was read as an 8-bit image";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.exr: not a PNG or JPEG"), std::string::npos)
        << e.what();
  }
  cv::Mat bgr(8, 16, CV_8UC3, cv::Scalar(30, 60, 90));
  ASSERT_TRUE(cv::imwrite(path("a.jpg"), bgr));
  const cv::Mat jpeg = readPng(path("a.jpg"));
  ASSERT_EQ(jpeg.size(), bgr.size());
  EXPECT_NEAR(jpeg.at<cv::Vec3b>(4, 8)[0], 90, 3);  // RGB order
}

TEST_F(ImageIo, MissingAndCorruptFilesNameTheFile) {
  try {
    readExr(path("nope.exr"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.exr"), std::string::npos);
  }
  std::ofstream(path("bad.exr")) << "not an exr";
  EXPECT_THROW(readExr(path("bad.exr")), Error);
  std::ofstream(path("bad.png")) << "not a png";
  EXPECT_THROW(readPng(path("bad.png")), Error);
}

// A PNG cut short (a copy interrupted, a card pulled) is refused with one message naming the
// file, before libpng would print its own line; a complete one still reads.
TEST_F(ImageIo, TruncatedPngIsRefusedByName) {
  cv::Mat image(64, 128, CV_8UC3);
  cv::randu(image, 0, 256);
  writePng(path("whole.png"), image);
  std::ifstream in(path("whole.png"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const size_t keep : {bytes.size() / 2, bytes.size() - 4, size_t(20)}) {
    std::ofstream(path("cut.png"), std::ios::binary) << bytes.substr(0, keep);
    try {
      readPng(path("cut.png"));
      FAIL() << "a PNG cut to " << keep << " of " << bytes.size() << " bytes was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cut.png: truncated PNG"), std::string::npos)
          << e.what();
    }
  }
  std::string renamed = bytes;
  renamed.replace(12, 4, "tEXt");  // the first chunk is no longer IHDR
  std::ofstream(path("first.png"), std::ios::binary) << renamed;
  try {
    readPng(path("first.png"));
    FAIL() << "a PNG not starting with IHDR was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("first chunk is not IHDR"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(bitEqual(readPng(path("whole.png")), image));
  // Bytes after IEND (some tools append them) do not make a complete PNG incomplete.
  std::ofstream(path("trailing.png"), std::ios::binary) << bytes << "trailing bytes";
  EXPECT_TRUE(bitEqual(readPng(path("trailing.png")), image));
}

TEST_F(ImageIo, FailedWriteLeavesNothingBehind) {
  EXPECT_THROW(writeAtomically(path("out.bin"),
                               [](const std::string& temp) {
                                 std::ofstream(temp) << "half";
                                 throw Error("disk full");
                               }),
               Error);
  EXPECT_TRUE(fs::is_empty(dir_));
  EXPECT_THROW(writeExr(path("no/such/dir/x.exr"), cv::Mat(2, 4, CV_32F, cv::Scalar(1))), Error);
}

// A failed write says why in one line: the missing folder, or a name OpenCV would not write a
// PNG under (".jpg" would silently give a JPEG).
TEST_F(ImageIo, WriteFailuresSayWhy) {
  const cv::Mat grey(2, 4, CV_8U, cv::Scalar(7));
  try {
    writePng(path("missing/x.png"), grey);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing does not exist"), std::string::npos) << e.what();
  }
  for (const char* name : {"x.jpg", "x"}) {
    try {
      writePng(path(name), grey);
      FAIL() << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("must end in .png"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(ImageIo, PlyHasHeaderAndBinaryVertices) {
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {-1, 0.5f, 4}};
  cloud.colors = {{1, 0, 0}, {0, 0, 1}};
  writePly(path("c.ply"), cloud);
  std::ifstream in(path("c.ply"), std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t end = all.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(all.find("element vertex 2"), std::string::npos);
  const std::string body = all.substr(end + 11);
  ASSERT_EQ(body.size(), 30u);
  float x[3];
  std::memcpy(x, body.data() + 15, 12);
  EXPECT_EQ(x[0], -1.f);
  EXPECT_EQ(x[2], 4.f);
  EXPECT_EQ(static_cast<uint8_t>(body[12]), 255);       // red of the first point
  EXPECT_EQ(static_cast<uint8_t>(body[15 + 14]), 255);  // blue of the second
}

}  // namespace
}  // namespace rig
