// rig::shortNumber: numbers in messages, six significant digits.
#include "pipeline/core/short_number.h"

#include <cstdio>

namespace rig {

std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace rig
