#include "clients/cli/command_line.hpp"

#include <algorithm>
#include <cmath>

namespace pitwall::cli {

CommandLine::CommandLine(const std::vector<std::string>& args,
                         const std::vector<std::string>& known,
                         const std::vector<std::string>& flags) {
  auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string key = a.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = key.find('='); eq != std::string::npos) {
      inline_value = key.substr(eq + 1);
      key = key.substr(0, eq);
    }
    if (contains(flags, key)) {
      // --flag=value would be read as the flag whatever the value says (--no-terminal=false).
      if (inline_value) throw UsageError("--" + key + " takes no value, got --" + a.substr(2));
      flags_set_.push_back(key);
      continue;
    }
    if (!contains(known, key)) throw UsageError("unknown option --" + key);
    if (!inline_value && i + 1 >= args.size()) {
      throw UsageError("option --" + key + " needs a value");
    }
    options_[key] = inline_value ? *inline_value : args[++i];
    repeated_[key].push_back(options_[key]);
  }
}

std::vector<std::string> CommandLine::options(const std::string& key) const {
  const auto it = repeated_.find(key);
  return it == repeated_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<std::string> CommandLine::option(const std::string& key) const {
  const auto it = options_.find(key);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::string CommandLine::required(const std::string& key) const {
  auto v = option(key);
  if (!v) throw UsageError("missing required option --" + key);
  return *v;
}

bool CommandLine::flag(const std::string& key) const {
  return std::find(flags_set_.begin(), flags_set_.end(), key) != flags_set_.end();
}

std::optional<double> CommandLine::number(const std::string& key) const {
  const auto v = option(key);
  if (!v) return std::nullopt;
  size_t used = 0;
  double d = 0.0;
  try {
    d = std::stod(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v->size() || !std::isfinite(d)) {
    throw UsageError("--" + key + " must be a finite number, got '" + *v + "'");
  }
  return d;
}

std::optional<int> CommandLine::integer(const std::string& key) const {
  const auto v = option(key);
  if (!v) return std::nullopt;
  size_t used = 0;
  long n = 0;
  try {
    n = std::stol(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v->size() || n < -1000000000L || n > 1000000000L) {
    throw UsageError("--" + key + " must be an integer, got '" + *v + "'");
  }
  return static_cast<int>(n);
}

}  // namespace pitwall::cli
