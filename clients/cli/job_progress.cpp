#include "clients/cli/job_progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

namespace pitwall::cli {

namespace {

bool isFinal(const std::string& event) {
  return event == "succeeded" || event == "failed" || event == "cancelled";
}

class ProgressDisplay {
 public:
  ProgressDisplay(std::int64_t job_id, bool quiet)
      : job_id_(job_id), tty_(isatty(STDERR_FILENO) == 1), quiet_(quiet) {}
  ~ProgressDisplay() {
    if (drawn_) std::fputc('\n', stderr);
  }
  void show(const std::string& event, const nlohmann::json& data) {
    if (quiet_) return;
    std::string text = event;
    double fraction = -1;
    if (event == "iteration" && data.is_object()) {
      const int it = data.value("iteration", 0);
      char line[160];
      std::snprintf(line, sizeof(line), "Ipopt iteration %d, objective %.4f, inf_pr %.1e", it,
                    data.value("objective", 0.0), data.value("inf_pr", 0.0));
      text = line;
      fraction = 1.0 - std::exp(-it / 30.0);
    } else if (event == "progress" && data.is_object()) {
      char line[160];
      std::snprintf(line, sizeof(line), "simulated %.1f s, %d lap(s)",
                    data.value("sim_time_s", 0.0), data.value("laps_completed", 0));
      text = line;
    } else if (data.is_object() && data.contains("reason")) {
      text += ": " + data.at("reason").get<std::string>();
    }
    if (!tty_) {
      std::fprintf(stderr, "job %lld: %s\n", static_cast<long long>(job_id_), text.c_str());
      return;
    }
    const int width = 30;
    const int filled = fraction < 0 ? 0 : static_cast<int>(fraction * width + 0.5);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, fraction < 0 ? ' ' : '.');
    std::fprintf(stderr, "\r\033[Kjob %lld [%s] %s", static_cast<long long>(job_id_), bar.c_str(),
                 text.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

 private:
  std::int64_t job_id_;
  bool tty_;
  bool quiet_;
  bool drawn_ = false;
};

}  // namespace

nlohmann::json jobSummary(const nlohmann::json& job) {
  nlohmann::json s = {{"id", job.at("id")},
                      {"type", job.at("type")},
                      {"state", job.at("state")},
                      {"track_id", job.at("track_id")},
                      {"vehicle_id", job.at("vehicle_id")},
                      {"error", job.at("error")}};
  const nlohmann::json& r = job.at("result");
  if (r.is_object()) {
    for (const char* key : {"lap_time_s", "iterations", "solve_time_s", "lap_times_s",
                            "max_track_violation_m", "solver_version"}) {
      if (r.contains(key)) s[key] = r.at(key);
    }
  }
  return s;
}

nlohmann::json waitForJob(ServerClient& client, std::int64_t job_id,
                          std::optional<std::chrono::seconds> timeout, bool quiet) {
  const auto deadline =
      timeout ? std::optional(std::chrono::steady_clock::now() + *timeout) : std::nullopt;
  const std::string job_path = "/v1/jobs/" + std::to_string(job_id);
  ProgressDisplay display(job_id, quiet);
  std::int64_t last_event = 0;
  bool timed_out = false;
  for (;;) {
    bool finished = false;
    try {
      client.streamEvents(job_path + "/events", last_event,
                          [&](const std::string& event, const nlohmann::json& data) {
                            display.show(event, data);
                            if (isFinal(event)) finished = true;
                            if (deadline && std::chrono::steady_clock::now() > *deadline) {
                              timed_out = true;
                            }
                            return !finished && !timed_out;
                          });
    } catch (const RemoteError& e) {
      // Every stream slot taken (503), or this client's share of them (429): fall back to
      // polling the job below.
      const int status = e.problem().is_object() ? e.problem().value("status", 0) : 0;
      if (status != 503 && status != 429) throw;
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    if (timed_out) break;
    const nlohmann::json job = client.getJson(job_path);
    const std::string state = job.at("state").get<std::string>();
    if (finished || isFinal(state)) return job;
    if (deadline && std::chrono::steady_clock::now() > *deadline) break;
    // The stream ended early (server restart, proxy): resume after a pause.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  throw RemoteError(kExitTimeout, "job " + std::to_string(job_id) + " did not finish within " +
                                      std::to_string(timeout->count()) + " s");
}

}  // namespace pitwall::cli
