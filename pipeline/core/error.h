// The one exception type the pipeline throws: a message meant to be shown to the user as is.
#pragma once

#include <stdexcept>
#include <string>

namespace rig {

// Thrown for bad input (missing or corrupt file, wrong size, bad number). The message names
// the file or value at fault, so the command line can print it as a single line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace rig
