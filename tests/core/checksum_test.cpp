// Tests of the SHA-256 checksums against known digests.
#include "pipeline/core/checksum.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"

namespace rig {
namespace {

TEST(Checksum, KnownDigests) {
  EXPECT_EQ(sha256OfBytes("", 0),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256OfBytes("abc", 3),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Checksum, FileMatchesBytesAndMissingFileIsNamed) {
  const std::string path = (std::filesystem::temp_directory_path() / "rig_checksum.bin").string();
  std::string data(200000, 'x');
  data[12345] = 'y';
  std::ofstream(path, std::ios::binary) << data;
  EXPECT_EQ(sha256OfFile(path), sha256OfBytes(data.data(), data.size()));
  std::remove(path.c_str());
  try {
    sha256OfFile(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rig_checksum.bin"), std::string::npos);
  }
}

}  // namespace
}  // namespace rig
