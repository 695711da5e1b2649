// The packaged /etc/rig/rigd.conf: rigd accepts it, and its paths are the ones the systemd unit
// makes writable (StateDirectory=, RuntimeDirectory=) and the package installs (the model).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "firmware/rigd/config.h"

namespace {

const std::string kPackaging = std::string(RIG_SOURCE_DIR) + "/packaging";
// packaging/rigd.conf.in as the build configured it (cmake/Packaging.cmake).
const std::string kPackagedConf = RIG_PACKAGED_RIGD_CONF;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The value of `key=` in the unit file, "" when absent.
std::string unitValue(const std::string& key) {
  std::smatch match;
  const std::string unit = readText(kPackaging + "/rigd.service");
  if (!std::regex_search(unit, match, std::regex("(^|\n)" + key + "=([^\n]*)"))) return "";
  return match[2];
}

bool isUnder(const std::string& path, const std::string& folder) {
  const std::string relative =
      std::filesystem::path(path).lexically_relative(folder).lexically_normal().string();
  return !relative.empty() && relative != "." && relative.rfind("..", 0) != 0;
}

TEST(PackagedConfig, RigdAcceptsItForLiveCameras) {
  const std::string path = kPackagedConf;
  const rig::daemon::DaemonConfig config = rig::daemon::loadConfig(path);
  EXPECT_NO_THROW(rig::daemon::requireLiveCameras(config, path));
  EXPECT_GE(config.buttonLine, 0) << "the packaged rig has a button";
}

TEST(PackagedConfig, WritablePathsAreTheUnitsDirectories) {
  const rig::daemon::DaemonConfig config = rig::daemon::loadConfig(kPackagedConf);
  const std::string state = "/var/lib/" + unitValue("StateDirectory");
  const std::string runtime = "/run/" + unitValue("RuntimeDirectory");
  ASSERT_NE(state, "/var/lib/");
  ASSERT_NE(runtime, "/run/");
  EXPECT_EQ(unitValue("ProtectSystem"), "strict") << "then only those folders are writable";
  EXPECT_EQ(config.storage, state);
  EXPECT_TRUE(isUnder(config.socket, runtime)) << config.socket << " not in " << runtime;
  EXPECT_TRUE(isUnder(config.calibration, state)) << config.calibration << " not in " << state;
  // The unit's ExecStart reads this very file.
  EXPECT_NE(unitValue("ExecStart").find("--config /etc/rig/rigd.conf"), std::string::npos);
}

TEST(PackagedConfig, ModelIsOneThePackageInstalls) {
  const rig::daemon::DaemonConfig config = rig::daemon::loadConfig(kPackagedConf);
  const std::string installed = "/usr/share/rig/models/";
  ASSERT_EQ(config.model.rfind(installed, 0), 0u) << config.model;
  const std::string name = config.model.substr(installed.size());
  EXPECT_TRUE(std::filesystem::is_regular_file(std::string(RIG_SOURCE_DIR) + "/models/" + name))
      << name << " is not in models/ (installed by models/CMakeLists.txt)";
}

}  // namespace
