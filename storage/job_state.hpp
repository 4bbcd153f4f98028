#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace pitwall::storage {

// Where a job is in its life: queued, then running, then one of the three final states. A running
// job whose worker died goes back to queued (JobStore::requeueOrFail). Stored by name, in the
// jobs.state column and the API's `state`, so the names below are a stored format.
enum class JobState { Queued, Running, Succeeded, Failed, Cancelled };

inline constexpr std::array<JobState, 5> kJobStates = {JobState::Queued, JobState::Running,
                                                       JobState::Succeeded, JobState::Failed,
                                                       JobState::Cancelled};

constexpr std::string_view jobStateName(JobState state) {
  switch (state) {
    case JobState::Queued:
      return "queued";
    case JobState::Running:
      return "running";
    case JobState::Succeeded:
      return "succeeded";
    case JobState::Failed:
      return "failed";
    case JobState::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

inline std::string toString(JobState state) {
  return std::string(jobStateName(state));
}

// A JSON value of a state is its name (nlohmann::json finds this by ADL; without it a scoped
// enum would be written as its number).
template <typename Json>
void to_json(Json& json, JobState state) {
  json = toString(state);
}

// nullopt for a name that is not a state (a query's filter, a corrupt row).
constexpr std::optional<JobState> parseJobState(std::string_view name) {
  for (JobState state : kJobStates) {
    if (jobStateName(state) == name) return state;
  }
  return std::nullopt;
}

constexpr bool isFinal(JobState state) {
  return state == JobState::Succeeded || state == JobState::Failed || state == JobState::Cancelled;
}

}  // namespace pitwall::storage
