// Starting programs of this build from tests, through the emulator when cross-built.
#include "tests/support/program_launcher.h"

#include <unistd.h>

#include <sstream>

namespace rig::testing {

const std::vector<std::string>& launcherPrefix() {
  static const std::vector<std::string> prefix = [] {
    std::vector<std::string> words;
#ifdef RIG_TEST_EMULATOR
    // CMake joined the emulator's words with spaces and refused words containing one.
    std::istringstream joined(RIG_TEST_EMULATOR);
    for (std::string word; joined >> word;) words.push_back(word);
#endif
    return words;
  }();
  return prefix;
}

namespace {

// One word for /bin/sh: single quotes, each ' inside written as '\''.
std::string shellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::string shellCommand(const std::string& program) {
  std::string command;
  for (const std::string& word : launcherPrefix()) command += shellQuoted(word) + " ";
  return command + shellQuoted(program);
}

ProgramArgv::ProgramArgv(const std::string& program, const std::vector<std::string>& arguments)
    : words_(launcherPrefix()) {
  words_.push_back(program);
  words_.insert(words_.end(), arguments.begin(), arguments.end());
  for (std::string& word : words_) pointers_.push_back(word.data());
  pointers_.push_back(nullptr);
}

void execProgram(const ProgramArgv& argv) {
  ::execv(argv.file(), argv.argv());
}

}  // namespace rig::testing
