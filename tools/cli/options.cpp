// Command-line option parsing for the `rig` subcommands.
#include "tools/cli/options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace rig::cli {

Options::Options(std::string command, std::string summary, std::string program)
    : command_(std::move(command)), program_(std::move(program)), summary_(std::move(summary)) {}

Options& Options::value(const std::string& name, const std::string& metavar,
                        const std::string& help, std::optional<std::string> fallback) {
  order_.push_back(name);
  specs_[name] = Spec{metavar, help, std::move(fallback), false, false};
  return *this;
}

Options& Options::required(const std::string& name, const std::string& metavar,
                           const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{metavar, help, std::nullopt, false, true};
  return *this;
}

Options& Options::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help, std::nullopt, true, false};
  return *this;
}

bool Options::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + arg + "'");
    std::string name = arg.substr(2);
    std::optional<std::string> inlineValue;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      inlineValue = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const auto spec = specs_.find(name);
    if (spec == specs_.end()) throw UsageError("unknown option --" + name + " (see --help)");
    if (values_.count(name)) throw UsageError("option --" + name + " given twice");
    if (spec->second.isFlag) {
      if (inlineValue) throw UsageError("option --" + name + " takes no value");
      values_[name] = "1";
      continue;
    }
    if (inlineValue) {
      values_[name] = *inlineValue;
    } else {
      if (i + 1 >= argc) throw UsageError("option --" + name + " needs a value");
      values_[name] = argv[++i];
    }
  }
  for (const auto& [name, spec] : specs_) {
    if (spec.isRequired && !values_.count(name)) {
      throw UsageError("missing required option --" + name + " (see --help)");
    }
  }
  return true;
}

bool Options::has(const std::string& name) const {
  return values_.count(name) > 0 || (specs_.count(name) && specs_.at(name).fallback.has_value());
}

std::string Options::text(const std::string& name) const {
  if (const auto it = values_.find(name); it != values_.end()) return it->second;
  const auto spec = specs_.find(name);
  if (spec != specs_.end() && spec->second.fallback) return *spec->second.fallback;
  throw UsageError("missing option --" + name);
}

double parseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
    throw UsageError(what + ": '" + text + "' is not a number");
  }
  return value;
}

double Options::number(const std::string& name) const {
  return parseNumber(text(name), "--" + name);
}

double Options::positive(const std::string& name) const {
  const double value = number(name);
  if (!(value > 0.0)) throw UsageError("--" + name + ": must be > 0, got " + text(name));
  return value;
}

long parseInteger(const std::string& text, const std::string& what) {
  const double value = parseNumber(text, what);
  if (value != std::floor(value) || std::fabs(value) > 1e15) {
    throw UsageError(what + ": '" + text + "' is not a whole number");
  }
  return static_cast<long>(value);
}

long Options::integer(const std::string& name) const {
  return parseInteger(text(name), "--" + name);
}

Eigen::Vector3d Options::vector3(const std::string& name) const {
  const std::string raw = text(name);
  std::vector<std::string> parts;
  std::stringstream stream(raw);
  for (std::string part; std::getline(stream, part, ',');) parts.push_back(part);
  if (parts.size() != 3) throw UsageError("--" + name + ": '" + raw + "' is not x,y,z");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = parseNumber(parts[k], "--" + name);
  return v;
}

cv::Size Options::equirectSize(const std::string& name) const {
  const std::string raw = text(name);
  const size_t x = raw.find('x');
  if (x == std::string::npos) throw UsageError("--" + name + ": '" + raw + "' is not HxW");
  const double a = parseNumber(raw.substr(0, x), "--" + name);
  const double b = parseNumber(raw.substr(x + 1), "--" + name);
  const double height = std::min(a, b);
  const double width = std::max(a, b);
  if (height < 2 || width != 2 * height || height != std::floor(height) || height > 16384) {
    throw UsageError("--" + name + ": '" + raw +
                     "' is not an equirect size (W = 2H, e.g. 512x1024)");
  }
  return {static_cast<int>(width), static_cast<int>(height)};
}

std::string Options::help() const {
  std::ostringstream out;
  out << "usage: " << program_ << (command_.empty() ? "" : " " + command_);
  for (const std::string& name : order_) {
    const Spec& spec = specs_.at(name);
    const std::string item = "--" + name + (spec.isFlag ? "" : " " + spec.metavar);
    out << " " << (spec.isRequired ? item : "[" + item + "]");
  }
  out << "\n\n" << summary_ << "\n\noptions:\n";
  for (const std::string& name : order_) {
    const Spec& spec = specs_.at(name);
    std::string left = "  --" + name + (spec.isFlag ? "" : " " + spec.metavar);
    if (left.size() < 26) left.resize(26, ' ');
    out << left << " " << spec.help;
    if (spec.fallback) out << " (default " << *spec.fallback << ")";
    out << "\n";
  }
  out << "  --help                   show this help\n";
  return out.str();
}

}  // namespace rig::cli
