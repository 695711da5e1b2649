// writeFolderAtomically: a folder of results appears whole or not at all, next to what an
// existing folder already holds (merge) or in its place (replace).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"

namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("rig-atomic-folder-" + name + "-" +
                        std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(dir);
  fs::remove_all(dir.string() + ".partial");
  return dir;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AtomicFolder, ANewFolderAppearsWithEveryFileAndNoPartial) {
  const fs::path dir = freshDir("new");
  rig::writeFolderAtomically(dir.string(), [&](const std::string& partial) {
    EXPECT_FALSE(fs::exists(dir));  // nothing under the final name while writing
    writeText(fs::path(partial) / "a.txt", "one");
    writeText(fs::path(partial) / "b.txt", "two");
  });
  EXPECT_EQ(readText(dir / "a.txt"), "one");
  EXPECT_EQ(readText(dir / "b.txt"), "two");
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  fs::remove_all(dir);
}

TEST(AtomicFolder, AnExistingFolderKeepsItsOtherFilesAndGetsTheNewOnes) {
  const fs::path dir = freshDir("existing");
  fs::create_directories(dir);
  writeText(dir / "mine.txt", "keep");
  writeText(dir / "a.txt", "old");
  rig::writeFolderAtomically((dir / "").string(), [&](const std::string& partial) {
    writeText(fs::path(partial) / "a.txt", "new");
  });
  EXPECT_EQ(readText(dir / "mine.txt"), "keep");
  EXPECT_EQ(readText(dir / "a.txt"), "new");
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  fs::remove_all(dir);
}

TEST(AtomicFolder, ReplacingSwapsTheWholeFolderAndKeepsTheOldOneOnFailure) {
  const fs::path dir = freshDir("replace");
  fs::create_directories(dir);
  writeText(dir / "stale.txt", "from the last run");
  writeText(dir / "a.txt", "old");
  EXPECT_THROW(rig::writeFolderAtomically(
                   dir.string(),
                   [&](const std::string& partial) {
                     writeText(fs::path(partial) / "a.txt", "half");
                     throw rig::Error("disk full");
                   },
                   rig::ExistingFolder::kReplace),
               rig::Error);
  EXPECT_EQ(readText(dir / "a.txt"), "old");
  EXPECT_TRUE(fs::exists(dir / "stale.txt"));
  rig::writeFolderAtomically(
      dir.string(),
      [&](const std::string& partial) {
        EXPECT_EQ(readText(dir / "a.txt"), "old");  // the old folder is whole while writing
        writeText(fs::path(partial) / "a.txt", "new");
      },
      rig::ExistingFolder::kReplace);
  EXPECT_EQ(readText(dir / "a.txt"), "new");
  EXPECT_FALSE(fs::exists(dir / "stale.txt"));
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  EXPECT_FALSE(fs::exists(dir.string() + ".old"));
  fs::remove_all(dir);
}

TEST(AtomicFolder, AFailedWriteLeavesNoFolderAndNoPartial) {
  const fs::path dir = freshDir("failed");
  EXPECT_THROW(rig::writeFolderAtomically(dir.string(),
                                          [&](const std::string& partial) {
                                            writeText(fs::path(partial) / "a.txt", "half");
                                            throw rig::Error("disk full");
                                          }),
               rig::Error);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  // An existing folder stays as it was.
  fs::create_directories(dir);
  writeText(dir / "a.txt", "old");
  EXPECT_THROW(rig::writeFolderAtomically(dir.string(),
                                          [&](const std::string& partial) {
                                            writeText(fs::path(partial) / "a.txt", "half");
                                            throw std::runtime_error("crash");
                                          }),
               std::runtime_error);
  EXPECT_EQ(readText(dir / "a.txt"), "old");
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  fs::remove_all(dir);
}

TEST(AtomicFolder, AStalePartialIsReplacedAndAFileInTheWayIsOneError) {
  const fs::path dir = freshDir("stale");
  fs::create_directories(dir.string() + ".partial");
  writeText(dir.string() + ".partial/leftover.txt", "from a crash");
  rig::writeFolderAtomically(dir.string(), [&](const std::string& partial) {
    writeText(fs::path(partial) / "a.txt", "one");
  });
  EXPECT_FALSE(fs::exists(dir / "leftover.txt"));
  EXPECT_TRUE(fs::exists(dir / "a.txt"));
  fs::remove_all(dir);
  writeText(dir, "a file, not a folder");
  try {
    rig::writeFolderAtomically(dir.string(), [](const std::string&) {});
    FAIL() << "no error";
  } catch (const rig::Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  fs::remove(dir);
}

}  // namespace
