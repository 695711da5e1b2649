// Command-line option parsing for the `rig` subcommands: typed values, validation, --help.
#pragma once

// Written by hand rather than with cv::CommandLineParser because that parser accepts unknown
// options and malformed numbers silently; every bad option here must be one clear error line.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig::cli {

// Thrown for a bad command line; main() prints it as "rig <command>: <message>" and exits 2.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

class Options {
 public:
  // `command` is a `rig` subcommand ("usage: rig <command>"); `program` names a program of its
  // own instead (rigd): "usage: <program>".
  Options(std::string command, std::string summary, std::string program = "rig");

  // Declares --name VALUE. `metavar` names the value in --help; an empty `fallback` with
  // required = true makes the option mandatory.
  Options& value(const std::string& name, const std::string& metavar, const std::string& help,
                 std::optional<std::string> fallback = std::nullopt);
  Options& required(const std::string& name, const std::string& metavar, const std::string& help);
  // Declares a boolean --name.
  Options& flag(const std::string& name, const std::string& help);

  // Parses argv (argv[0] is the subcommand). Returns false after printing help for --help.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;
  bool flagSet(const std::string& name) const { return has(name); }
  std::string text(const std::string& name) const;
  double number(const std::string& name) const;            // finite
  double positive(const std::string& name) const;          // finite and > 0
  long integer(const std::string& name) const;             // whole number
  Eigen::Vector3d vector3(const std::string& name) const;  // "x,y,z"
  // "HxW" or "WxH" of an equirect size (W = 2H), returned as (width, height).
  cv::Size equirectSize(const std::string& name) const;

  std::string help() const;

 private:
  struct Spec {
    std::string metavar;
    std::string help;
    std::optional<std::string> fallback;
    bool isFlag = false;
    bool isRequired = false;
  };
  std::string command_;
  std::string program_;
  std::string summary_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
};

// Parses a finite double; throws UsageError naming `what` otherwise.
double parseNumber(const std::string& text, const std::string& what);
// Parses a whole number (as a finite double without a fraction); throws UsageError naming `what`
// otherwise.
long parseInteger(const std::string& text, const std::string& what);

}  // namespace rig::cli
