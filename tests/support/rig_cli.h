// Running the built `rig` binary from tests: exit code and combined output of one invocation.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace rig::testing {

struct RigRun {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};

// The `rig` binary of this build tree.
std::string rigBinary();
// Runs `rig <arguments>` through the shell (arguments are passed as written), through the
// emulator when cross-built (tests/support/program_launcher.h).
RigRun runRig(const std::string& arguments);
// Number of lines in `text` (a one-line error has exactly one).
size_t lineCount(const std::string& text);
// A refusal as the CLI promises it: exit code `exitCode`, exactly one line of output, and that
// line names `naming` (the file, option or value that is wrong). Use as
// EXPECT_TRUE(isOneLineRefusal(run, 1, "bad.rnm")); the failure message shows the output.
::testing::AssertionResult isOneLineRefusal(const RigRun& run, int exitCode,
                                            const std::string& naming);

}  // namespace rig::testing
