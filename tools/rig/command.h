// The registry of `rig` subcommands: each cmd_*.cpp registers itself with RIG_COMMAND.
#pragma once

#include <string>
#include <vector>

namespace rig::cli {

// argv[0] is the subcommand name. Returns the process exit code; throws rig::Error for bad
// input and UsageError for a bad command line (main() turns both into one line on stderr).
using CommandFunction = int (*)(int argc, char** argv);

struct Command {
  std::string name;
  std::string summary;
  CommandFunction run;
};

std::vector<Command>& commandRegistry();

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary, CommandFunction run) {
    commandRegistry().push_back({name, summary, run});
  }
};

}  // namespace rig::cli

// The subcommand sources are compiled into the `rig` executable itself (not a static library),
// so these registrars are never dropped by the linker.
#define RIG_COMMAND(name, summary, function) \
  static const ::rig::cli::CommandRegistrar rigCommandRegistrar_##function(name, summary, function)
