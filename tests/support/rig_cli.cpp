// Running the built `rig` binary from tests.
#include "tests/support/rig_cli.h"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>

#include "tests/support/program_launcher.h"

namespace rig::testing {

std::string rigBinary() {
  return std::string(RIG_BINARY_DIR) + "/tools/rig/rig";
}

RigRun runRig(const std::string& arguments) {
  // shellCommand puts the emulator in front when cross-built: popen's shell is the host's.
  RigRun run;
  FILE* pipe = ::popen((shellCommand(rigBinary()) + " " + arguments + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  std::array<char, 512> buffer;
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) {
    run.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

size_t lineCount(const std::string& text) {
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

::testing::AssertionResult isOneLineRefusal(const RigRun& run, int exitCode,
                                            const std::string& naming) {
  if (run.exitCode != exitCode)
    return ::testing::AssertionFailure()
           << "exit code " << run.exitCode << ", not " << exitCode << "; output:\n"
           << run.output;
  if (lineCount(run.output) != 1)
    return ::testing::AssertionFailure() << lineCount(run.output) << " lines of output, not one:\n"
                                         << run.output;
  if (run.output.find(naming) == std::string::npos)
    return ::testing::AssertionFailure()
           << "the error does not name '" << naming << "': " << run.output;
  return ::testing::AssertionSuccess();
}

}  // namespace rig::testing
