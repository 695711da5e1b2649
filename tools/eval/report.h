// The outputs of `rig eval`: a plain-text table (metric x region) and a JSON file of every number.
#pragma once

#include <string>

#include "tools/eval/evaluate.h"

namespace rig::eval {

// Lists the pairs found and those missing, then one row per metric and region with units.
std::string formatReport(const EvalReport& report);

// Every score, the files it came from and the quantities not evaluated, as JSON text.
std::string reportJson(const EvalReport& report);

// Writes reportJson() to `path` atomically (temporary name, then rename).
void writeReportJson(const std::string& path, const EvalReport& report);

}  // namespace rig::eval
