#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"

namespace pitwall::cli {

// The flags of `pitwall submit` for the job options, made from the API's option table
// (api/job_option_table.hpp), so every option a job takes is a flag and none can drift: each
// option `name` is --name with '-' for '_' (--vx-max-mps), plus the older spellings the table
// lists (--vmax); a boolean also has --no-name. The values are typed by the option's kind and
// judged by the server.

// Every value flag and every switch of the options of every job type.
std::vector<std::string> jobOptionValueFlags();
std::vector<std::string> jobOptionSwitches();

// The "options" object of a job of `job_type` from the flags given; UsageError for an option
// of another job type or a value that is not of the option's kind.
nlohmann::json jobOptionsFromFlags(const CommandLine& cl, const std::string& job_type);

// The usage lines of `pitwall submit --help` for the options of `job_type`.
std::string jobOptionFlagsUsage(const std::string& job_type);

}  // namespace pitwall::cli
