#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pitwall::cli {

// Exit codes a script can rely on.
enum ExitCode : int {
  kExitOk = 0,
  kExitNotSolved = 1,  // the solver ran and did not produce a valid result
  kExitUsage = 2,      // bad command line
  kExitBadInput = 3,   // a track or vehicle file was rejected
  kExitIoError = 4,    // an output file could not be written
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "--key value" options and positional arguments of one subcommand. Every option must be one of
// `known`; a flag in `flags` takes no value.
class CommandLine {
 public:
  CommandLine(const std::vector<std::string>& args, const std::vector<std::string>& known,
              const std::vector<std::string>& flags = {});

  // The last value given for the key; options() every value, in order (a repeated option).
  std::optional<std::string> option(const std::string& key) const;
  std::vector<std::string> options(const std::string& key) const;
  std::string required(const std::string& key) const;
  bool flag(const std::string& key) const;
  std::optional<double> number(const std::string& key) const;
  std::optional<int> integer(const std::string& key) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> options_;
  std::map<std::string, std::vector<std::string>> repeated_;
  std::vector<std::string> flags_set_;
  std::vector<std::string> positional_;
};

}  // namespace pitwall::cli
