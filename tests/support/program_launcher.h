// Starting programs of this build from tests: directly on the host, through the emulator when
// the tree is cross-built (the host's shell and exec cannot start an aarch64 program).
#pragma once

#include <string>
#include <vector>

namespace rig::testing {

// The words put in front of a program of this build to run it: none natively; when cross-built,
// CMAKE_CROSSCOMPILING_EMULATOR (e.g. qemu-aarch64-static -cpu max -L <sysroot>), the same
// emulator ctest runs the test itself under.
const std::vector<std::string>& launcherPrefix();

// `program` as the start of a /bin/sh command line, the launcher in front, each word quoted;
// append the arguments (as shell words) after it.
std::string shellCommand(const std::string& program);

// An argv for execv that runs `program` with `arguments` through the launcher. Build it before
// fork(), so the child only calls execv (no allocation after fork in a threaded test).
class ProgramArgv {
 public:
  ProgramArgv(const std::string& program, const std::vector<std::string>& arguments);
  ProgramArgv(const ProgramArgv&) = delete;  // argv() points into words_
  ProgramArgv& operator=(const ProgramArgv&) = delete;

  // What to pass to execv: the emulator when cross-built, else the program.
  const char* file() const { return words_.front().c_str(); }
  char* const* argv() const { return pointers_.data(); }
  const std::vector<std::string>& words() const { return words_; }

 private:
  std::vector<std::string> words_;
  std::vector<char*> pointers_;  // into words_, then nullptr
};

// execv(argv.file(), argv.argv()); returns only when exec failed (the caller _exit()s).
void execProgram(const ProgramArgv& argv);

}  // namespace rig::testing
