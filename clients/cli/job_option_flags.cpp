#include "clients/cli/job_option_flags.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "api/job_option_table.hpp"

namespace pitwall::cli {

namespace {

using api::JobOption;
using api::OptionKind;

std::string bare(const std::string& flag) {
  return flag.substr(2);  // without "--"
}

// Every spelling of the option's value flag, the table's own first.
std::vector<std::string> valueFlagsOf(const JobOption& o) {
  std::vector<std::string> flags = {bare(api::cliFlagOf(o))};
  if (o.kind != OptionKind::Boolean) {
    for (const std::string& alias : o.cli_aliases) flags.push_back(alias);
  }
  return flags;
}

std::vector<std::string> switchesOf(const JobOption& o) {
  if (o.kind != OptionKind::Boolean) return {};
  std::vector<std::string> flags = {"no-" + bare(api::cliFlagOf(o))};
  for (const std::string& alias : o.cli_aliases) flags.push_back("no-" + alias);
  return flags;
}

nlohmann::json typedValue(const JobOption& o, const std::string& flag, const std::string& text) {
  const auto bad = [&](const std::string& what) {
    return UsageError("--" + flag + " must be " + what + ", got '" + text + "'");
  };
  if (o.nullable && (text == "none" || text == "null")) return nullptr;
  switch (o.kind) {
    case OptionKind::Integer:
    case OptionKind::Id: {
      char* end = nullptr;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0') throw bad(o.nullable ? "an integer or none" : "an integer");
      return v;
    }
    case OptionKind::Number: {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v)) {
        throw bad(o.nullable ? "a finite number or none" : "a finite number");
      }
      return v;
    }
    case OptionKind::Boolean:
      if (text == "true" || text == "yes" || text == "on" || text == "1") return true;
      if (text == "false" || text == "no" || text == "off" || text == "0") return false;
      throw bad("true or false");
    case OptionKind::Choice:
      return text;
  }
  return text;
}

std::string kindHint(const JobOption& o) {
  switch (o.kind) {
    case OptionKind::Integer:
      return "N";
    case OptionKind::Number:
      return o.unit.empty() ? "X" : o.unit == "m/s" ? "MPS" : o.unit == "s" ? "S" : "M";
    case OptionKind::Boolean:
      return "true|false";
    case OptionKind::Id:
      return "ID";
    case OptionKind::Choice: {
      std::string text;
      for (const std::string& c : o.choices) text += (text.empty() ? "" : "|") + c;
      return text;
    }
  }
  return "V";
}

}  // namespace

std::vector<std::string> jobOptionValueFlags() {
  std::vector<std::string> out;
  for (const JobOption& o : api::jobOptionTable()) {
    for (const std::string& f : valueFlagsOf(o)) out.push_back(f);
  }
  return out;
}

std::vector<std::string> jobOptionSwitches() {
  std::vector<std::string> out;
  for (const JobOption& o : api::jobOptionTable()) {
    for (const std::string& f : switchesOf(o)) out.push_back(f);
  }
  return out;
}

nlohmann::json jobOptionsFromFlags(const CommandLine& cl, const std::string& job_type) {
  nlohmann::json options = nlohmann::json::object();
  for (const JobOption& o : api::jobOptionTable()) {
    std::vector<std::pair<std::string, nlohmann::json>> given;
    for (const std::string& flag : valueFlagsOf(o)) {
      if (auto text = cl.option(flag)) given.emplace_back(flag, typedValue(o, flag, *text));
    }
    for (const std::string& flag : switchesOf(o)) {
      if (cl.flag(flag)) given.emplace_back(flag, false);
    }
    if (given.empty()) continue;
    if (o.job_type != job_type) {
      throw UsageError("--" + given.front().first + " is an option of " + o.job_type +
                       " jobs; this is a " + job_type + " job");
    }
    if (given.size() > 1) {
      throw UsageError("--" + given[0].first + " and --" + given[1].first + " both set " + o.name);
    }
    options[o.name] = given.front().second;
  }
  return options;
}

std::string jobOptionFlagsUsage(const std::string& job_type) {
  std::ostringstream out;
  for (const JobOption* o : api::jobOptionsOf(job_type)) {
    std::string flag = api::cliFlagOf(*o) + " " + kindHint(*o);
    for (const std::string& s : switchesOf(*o)) flag += ", --" + s;
    for (const std::string& alias : o->cli_aliases) {
      if (o->kind != OptionKind::Boolean) flag += ", --" + alias;
    }
    out << "  " << flag << "\n      " << o->doc << "\n";
  }
  return out.str();
}

}  // namespace pitwall::cli
