// The launcher for programs under test: quoting, argv layout, and a real start of a program of
// this build (the test binary itself), which under a cross-build only works through the emulator.
#include "tests/support/program_launcher.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace rig::testing {
namespace {

std::string selfPath() {
  return std::filesystem::read_symlink("/proc/self/exe").string();
}

TEST(ProgramLauncher, ArgvIsThePrefixThenProgramAndArgumentsThenNull) {
  const ProgramArgv argv("/some/program", {"--flag", "a value", ""});
  const auto& prefix = launcherPrefix();
  ASSERT_EQ(argv.words().size(), prefix.size() + 4);
  for (size_t i = 0; i < prefix.size(); ++i) EXPECT_EQ(argv.words()[i], prefix[i]);
  EXPECT_EQ(argv.words()[prefix.size()], "/some/program");
  EXPECT_EQ(argv.words().back(), "");
  EXPECT_STREQ(argv.file(), prefix.empty() ? "/some/program" : prefix.front().c_str());
  for (size_t i = 0; i < argv.words().size(); ++i) {
    EXPECT_EQ(argv.argv()[i], argv.words()[i].c_str());
  }
  EXPECT_EQ(argv.argv()[argv.words().size()], nullptr);
}

TEST(ProgramLauncher, ShellCommandQuotesEveryWord) {
  // Natively just the quoted program; cross-built the emulator's words quoted in front.
  const std::string expected = "'/tmp/a b'\\''c'";
  const std::string command = shellCommand("/tmp/a b'c");
  ASSERT_GE(command.size(), expected.size());
  EXPECT_EQ(command.substr(command.size() - expected.size()), expected);
  std::string prefix;
  for (const std::string& word : launcherPrefix()) prefix += "'" + word + "' ";
  EXPECT_EQ(command, prefix + expected);
}

TEST(ProgramLauncher, StartsAProgramOfThisBuildThroughTheShellAndExec) {
  const std::string self = selfPath();
  const std::string list = shellCommand(self) + " --gtest_filter=ProgramLauncher.Nothing";
  const int status = std::system((list + " >/dev/null 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << list;

  const ProgramArgv argv(self, {"--gtest_filter=ProgramLauncher.Nothing"});
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execProgram(argv);
    ::_exit(127);
  }
  int childStatus = 0;
  ASSERT_EQ(::waitpid(pid, &childStatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(childStatus));
  EXPECT_EQ(WEXITSTATUS(childStatus), 0) << "exec of " << argv.file() << " failed";
}

}  // namespace
}  // namespace rig::testing
