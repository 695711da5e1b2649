// Entry point of the `rig` command line: dispatches to the registered subcommands.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <opencv2/core.hpp>

#include "pipeline/core/error.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace rig::cli {
std::vector<Command>& commandRegistry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace rig::cli

namespace {

void printUsage(std::ostream& out) {
  auto commands = rig::cli::commandRegistry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  out << "usage: rig <command> [options]   (rig <command> --help for its options)\n\n"
         "The command line of the 360 stereo capture rig.\n\ncommands:\n";
  for (const auto& command : commands) {
    std::string name = "  " + command.name;
    name.resize(std::max<size_t>(name.size() + 1, 14), ' ');
    out << name << command.summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    printUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  const auto& commands = rig::cli::commandRegistry();
  const auto command =
      std::find_if(commands.begin(), commands.end(), [&](const auto& c) { return c.name == name; });
  if (command == commands.end()) {
    std::cerr << "rig: unknown command '" << name << "' (see rig --help)\n";
    return 2;
  }
  // OpenCV prints its own errors to stderr; ours are reported once, below.
  cv::redirectError([](int, const char*, const char*, const char*, int, void*) { return 0; });
  try {
    return command->run(argc - 1, argv + 1);
  } catch (const rig::cli::UsageError& e) {
    std::cerr << "rig " << name << ": " << e.what() << "\n";
    return 2;
  } catch (const rig::Error& e) {
    std::cerr << "rig " << name << ": " << e.what() << "\n";
    return 1;
  } catch (const cv::Exception& e) {
    std::cerr << "rig " << name << ": internal error: " << e.err << " in " << e.func << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rig " << name << ": " << e.what() << "\n";
    return 1;
  }
}
