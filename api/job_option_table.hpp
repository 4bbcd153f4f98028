#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/worker_bounds.hpp"

namespace pitwall::api {

// The one table of job options (docs/api.md "Job options"): name, kind, range, default and doc
// of every option of every job type. The API's validation (normalizeJobOptions), the defaults
// of GET /v1/job-options and its field list (from which the web page builds its form), the
// flags of `pitwall submit` and the option table in docs/api.md are all made from it, so none
// of them can disagree with another. A new option is one entry here, plus the line that hands
// it to the solver (job_options.cpp).

enum class OptionKind {
  Integer,  // a JSON integer within [min, max]
  Number,   // a finite JSON number within [min, max]
  Boolean,
  Choice,  // one of `choices`
  Id,      // the id of a stored resource (>= 1)
};

const char* toString(OptionKind kind);

// What a default or an extra check may depend on: the options validated before it (table
// order) and the limits of the server's workers.
struct OptionContext {
  const nlohmann::json& so_far;
  const WorkerBounds& bounds;
};

struct JobOption {
  std::string job_type;  // "lto" | "sim" | "identify"
  std::string name;      // the key in "options"
  OptionKind kind = OptionKind::Number;
  double min = 0.0;  // Integer, Number
  double max = 0.0;
  std::vector<std::string> choices;  // Choice; the first is the default unless `fixed_default`
  // null is a value of its own (for example "no bound", "the job's car"), and the default when
  // `fixed_default` is null.
  bool nullable = false;
  nlohmann::json fixed_default;  // used unless `default_of` is set
  std::function<nlohmann::json(const OptionContext&)> default_of;
  std::string default_text;  // how the docs and --help say a `default_of` default
  // Bounds past the range that depend on the context (memory, the job time limit): throws
  // ApiError naming options.<name>.
  std::function<void(const nlohmann::json& value, const OptionContext&)> check;
  std::string unit;   // SI unit, "" when dimensionless
  std::string label;  // a few words, the web page's field label
  std::string doc;    // one or two sentences: the docs, `pitwall submit --help`, the tooltip
  std::vector<std::string> cli_aliases;  // older flag spellings: "vmax" for --vx-max-mps
};

// Every option, each job type's in the order they are validated.
const std::vector<JobOption>& jobOptionTable();
std::vector<const JobOption*> jobOptionsOf(const std::string& job_type);
const JobOption* findJobOption(const std::string& job_type, const std::string& name);

// "--vx-max-mps": the name with '-' for '_'.
std::string cliFlagOf(const JobOption& option);

// Validates a request's "options" object of a job of `job_type` against the table (ApiError
// naming "options.<key>") and returns it with every default filled in.
nlohmann::json normalizeJobOptions(const std::string& job_type, const nlohmann::json& options,
                                   const WorkerBounds& bounds);

// The default of the option given the options before it (what a job without it stores).
nlohmann::json defaultOf(const JobOption& option, const OptionContext& context);

// One object per option of the type, for clients that build their fields from it: name, kind,
// min, max, choices, nullable, default (with no other option set), default_text, unit, label,
// doc, cli_flag.
nlohmann::json jobOptionFieldsJson(const std::string& job_type, const WorkerBounds& bounds);

// The table as docs/api.md shows it (markdown, one table per job type).
std::string jobOptionsMarkdown(const WorkerBounds& bounds);

}  // namespace pitwall::api
