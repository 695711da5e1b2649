// Finding the shipped model files: the installed location, the source tree, and the error.
#include "pipeline/rnnet/shipped_model.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace fs = std::filesystem;

namespace {

TEST(ShippedModel, FindsTheSourceTreeCopyWhenNothingIsInstalled) {
  const std::string found = rig::rnnet::findShippedModel(rig::rnnet::kShippedInt8Model, "test");
  EXPECT_TRUE(fs::is_regular_file(found)) << found;
  EXPECT_EQ(fs::path(found).filename(), rig::rnnet::kShippedInt8Model);
  EXPECT_TRUE(fs::equivalent(fs::path(found).parent_path(), RIG_MODELS_DIR)) << found;
}

TEST(ShippedModel, FindsAnInstalledCopyBesideTheExecutable) {
  // <exe dir>/../share/rig/models, as the package lays it out; a name of this process's own so
  // that no other test running at the same time can see it.
  const fs::path installed =
      fs::read_symlink("/proc/self/exe").parent_path() / ".." / "share" / "rig" / "models";
  const std::string name = "shipped-model-test-" + std::to_string(getpid()) + ".rnm";
  fs::create_directories(installed);
  { std::ofstream(installed / name) << "model"; }
  // Leaves no trace: the file, then whichever of the folders are empty (remove() keeps the rest).
  const auto cleanUp = [&] {
    std::error_code ec;
    fs::remove(installed / name, ec);
    for (fs::path dir = installed; dir.filename() != ".."; dir = dir.parent_path()) {
      fs::remove(dir, ec);
    }
  };
  std::string found;
  try {
    found = rig::rnnet::findShippedModel(name, "test");
  } catch (...) {
    cleanUp();
    throw;
  }
  cleanUp();
  EXPECT_FALSE(fs::exists(installed / name));
  EXPECT_EQ(found, (installed / name).lexically_normal().string());
}

TEST(ShippedModel, AMissingModelNamesItAndEveryPlaceTried) {
  try {
    rig::rnnet::findShippedModel("no-such-model.rnm", "process.model", "pass --model");
    FAIL() << "no error for a model that is nowhere";
  } catch (const rig::Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("process.model: shipped model no-such-model.rnm not found (tried ", 0),
              0u)
        << message;
    EXPECT_NE(message.find("share/rig/models/no-such-model.rnm"), std::string::npos) << message;
    EXPECT_NE(
        message.find((fs::path(RIG_MODELS_DIR) / "no-such-model.rnm").lexically_normal().string()),
        std::string::npos)
        << message;
    EXPECT_EQ(message.substr(message.size() - 14), "; pass --model") << message;
  }
}

}  // namespace
