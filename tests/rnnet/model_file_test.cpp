// The model file: round trip, and a clear rig::Error (never a crash) for every kind of damage.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/rnnet/crc32.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/model_file.h"
#include "tests/rnnet/test_support.h"

namespace rig::rnnet {
namespace {

namespace fs = std::filesystem;

std::vector<char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rnnet_model_file_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    original_ = readBytes(test::dataDir() + "/tiny.rnnet");
    ASSERT_GT(original_.size(), kModelHeaderSize);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `bytes` to a file and expects loading it to throw rig::Error containing `expected`.
  void expectRefused(const std::vector<char>& bytes, const std::string& expected) {
    const std::string path = (dir_ / "damaged.rnnet").string();
    writeBytes(path, bytes);
    try {
      readModelFile(path);
      ADD_FAILURE() << "accepted a file that should fail with: " << expected;
    } catch (const rig::Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
  }

  // Rewrites the payload and fixes the header's length and checksum, so only the content is bad.
  std::vector<char> withPayload(const std::vector<char>& payload) {
    std::vector<char> bytes(original_.begin(), original_.begin() + kModelHeaderSize);
    bytes.insert(bytes.end(), payload.begin(), payload.end());
    const uint32_t crc = crc32(payload.data(), payload.size());
    const uint64_t size = payload.size();
    std::memcpy(bytes.data() + 12, &crc, 4);
    std::memcpy(bytes.data() + 16, &size, 8);
    return bytes;
  }

  std::vector<char> payloadWithJson(const std::string& json) {
    std::vector<char> payload(8 + json.size());
    const uint64_t size = json.size();
    std::memcpy(payload.data(), &size, 8);
    std::memcpy(payload.data() + 8, json.data(), json.size());
    return payload;
  }

  fs::path dir_;
  std::vector<char> original_;
};

TEST_F(ModelFileTest, Crc32MatchesZlib) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);  // the standard check value
  EXPECT_EQ(crc32("", 0), 0u);
}

TEST_F(ModelFileTest, RoundTripKeepsTheGraphAndResults) {
  const Model model = Model::load(test::dataDir() + "/tiny.rnnet");
  const std::string path = (dir_ / "copy.rnnet").string();
  model.save(path);
  const Model copy = Model::load(path);
  ASSERT_EQ(copy.graph().nodes.size(), model.graph().nodes.size());
  const Tensor input = test::goldenInput(128, 256);
  const auto a = model.runTensor(input, {});
  const auto b = copy.runTensor(input, {});
  EXPECT_EQ(a.first.f, b.first.f);
  EXPECT_EQ(a.second.f, b.second.f);
}

TEST_F(ModelFileTest, RefusesMissingFile) {
  EXPECT_THROW(readModelFile((dir_ / "absent.rnnet").string()), rig::Error);
}

TEST_F(ModelFileTest, RefusesWrongMagic) {
  std::vector<char> bytes = original_;
  bytes[0] = 'X';
  expectRefused(bytes, "bad magic");
  expectRefused({'h', 'i'}, "bad magic");
  expectRefused({}, "bad magic");
}

TEST_F(ModelFileTest, RefusesWrongVersion) {
  std::vector<char> bytes = original_;
  const uint32_t future = kModelVersion + 1;
  std::memcpy(bytes.data() + 8, &future, 4);
  expectRefused(bytes, "unsupported RN-Net model file version 2");
}

TEST_F(ModelFileTest, RefusesTruncatedAndOverlongFiles) {
  for (size_t keep : {kModelHeaderSize, original_.size() / 2, original_.size() - 1}) {
    expectRefused(std::vector<char>(original_.begin(), original_.begin() + static_cast<long>(keep)),
                  "truncated");
  }
  std::vector<char> longer = original_;
  longer.push_back(0);
  expectRefused(longer, "over-long");
}

TEST_F(ModelFileTest, RefusesCorruptedPayload) {
  for (size_t at : {kModelHeaderSize + 3, original_.size() / 2, original_.size() - 1}) {
    std::vector<char> bytes = original_;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
    expectRefused(bytes, "CRC-32 mismatch");
  }
}

TEST_F(ModelFileTest, RefusesMalformedOrInconsistentGraphs) {
  expectRefused(withPayload(payloadWithJson("{not json")), "malformed model graph");
  expectRefused(withPayload(payloadWithJson("{\"values\": 2}")), "malformed model graph");
  std::vector<char> badLength = payloadWithJson("{}");
  const uint64_t huge = 1000;
  std::memcpy(badLength.data(), &huge, 8);
  expectRefused(withPayload(badLength), "bad JSON length");
  expectRefused(
      withPayload(payloadWithJson(
          R"({"values":2,"input":0,"input_channels":4,"outputs":{"reflectance":1,"normal":1},)"
          R"("nodes":[{"op":"warp","in":[0],"out":1}]})")),
      "unknown op 'warp'");
  // A conv whose weight tensor points past the end of the blob.
  expectRefused(
      withPayload(payloadWithJson(
          R"({"values":2,"input":0,"input_channels":4,"outputs":{"reflectance":1,"normal":1},)"
          R"("nodes":[{"op":"conv","in":[0],"out":1,"k":1,"pad":0,"cin":4,"cout":3,)"
          R"("weight":{"dtype":"f32","shape":[3,1,1,4],"offset":0,"bytes":48},)"
          R"("bias":{"dtype":"f32","shape":[3],"offset":48,"bytes":12}}]})")),
      "lies outside the file");
  // Channel counts that do not chain (cin 5 on a 4-channel input).
  std::string json =
      R"({"values":2,"input":0,"input_channels":4,"outputs":{"reflectance":1,"normal":1},)"
      R"("nodes":[{"op":"conv","in":[0],"out":1,"k":1,"pad":0,"cin":5,"cout":3,)"
      R"("weight":{"dtype":"f32","shape":[3,1,1,5],"offset":0,"bytes":60},)"
      R"("bias":{"dtype":"f32","shape":[3],"offset":60,"bytes":12}}]})";
  std::vector<char> payload = payloadWithJson(json);
  payload.resize(payload.size() + 72, 0);
  expectRefused(withPayload(payload), "cin 5 but the input has 4 channels");
  // A value used before it is defined.
  expectRefused(
      withPayload(payloadWithJson(
          R"({"values":3,"input":0,"input_channels":4,"outputs":{"reflectance":2,"normal":2},)"
          R"("nodes":[{"op":"sigmoid","in":[1],"out":2}]})")),
      "not defined before use");
}

}  // namespace
}  // namespace rig::rnnet
