// Numbers in messages: std::to_string(double) prints six decimals in full
// ("100000000000000000000.000000", "0.000000" for 1e-9), which hides the value a user typed; this
// prints it the way they would.
#pragma once

#include <string>

namespace rig {

// Up to six significant digits, no trailing zeros, exponent form for very large or small
// values: 0.25, 1280, 1e+20, 1e-09; "nan" and "inf" as such.
std::string shortNumber(double value);

}  // namespace rig
