#include "clients/cli/job_progress.hpp"

#include <unistd.h>

#include <algorithm>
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
    const std::string text = progressText(event, data);
    // The server's own estimate of the work done (api/job_progress_estimate.hpp).
    double fraction = -1;
    if (data.is_object() && data.contains("progress") && data.at("progress").is_number()) {
      fraction = data.at("progress").get<double>();
    }
    if (isFinal(event)) fraction = 1.0;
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

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

double number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}

}  // namespace

std::string ltoProgressText(const nlohmann::json& d) {
  const int grid = d.value("grid", 1);
  const std::string stage = d.value("stage", std::string("start"));
  std::string where;
  if (grid == 0) {
    where = "coarse start grid, " + std::to_string(d.value("grid_nodes", 0)) + " nodes";
  } else {
    where = "grid " + std::to_string(grid) + " of at most " +
            std::to_string(d.value("max_grids", 1)) + ", " +
            std::to_string(d.value("grid_nodes", 0)) + " nodes";
    if (stage == "retry") where += ", again from another start";
    if (stage == "fallback") where += ", again with MUMPS";
    if (stage == "energy") where += ", the energy budget narrowed";
  }
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, "objective %.4f, inf_pr %.1e", number(d, "objective"),
                number(d, "inf_pr"));
  return where + ": Ipopt iteration " + std::to_string(d.value("iteration", 0)) + " (" +
         std::to_string(d.value("solve_iteration", 0)) + " on this grid), " + numbers;
}

std::string simProgressText(const nlohmann::json& d) {
  const int done = d.value("laps_completed", 0);
  const int laps = d.value("laps", 0);
  std::string text = "lap " + std::to_string(std::min(done + 1, std::max(laps, done + 1)));
  if (laps > 0) text += " of " + std::to_string(laps);
  text +=
      ", s = " + fixed(number(d, "s_m"), 0) + " m, t = " + fixed(number(d, "sim_time_s"), 1) + " s";
  if (done > 0) {
    text += "; lap " + std::to_string(done) + ": " + fixed(number(d, "last_lap_s"), 3) + " s";
    const double lto = number(d, "lto_lap_time_s");
    if (lto > 0.0) {
      const double gap = 100.0 * (number(d, "last_lap_s") - lto) / lto;
      text += " (LTO " + fixed(lto, 3) + " s, " + (gap >= 0 ? "+" : "") + fixed(gap, 1) + "%)";
    }
  }
  return text;
}

std::string progressText(const std::string& event, const nlohmann::json& data) {
  if (!data.is_object()) return event;
  if (event == "iteration") return ltoProgressText(data);
  if (event == "progress") return simProgressText(data);
  if (event == "point" && data.contains("summary") && data.at("summary").is_object()) {
    // A sweep's point: its values and lap time.
    const nlohmann::json& s = data.at("summary");
    std::string text = "point " + std::to_string(data.value("stored", 0)) + "/" +
                       std::to_string(data.value("total", 0));
    if (s.contains("values") && s.at("values").is_object()) {
      for (auto it = s.at("values").begin(); it != s.at("values").end(); ++it) {
        if (it.value().is_number())
          text += " " + it.key() + "=" + fixed(it.value().get<double>(), 4);
      }
    }
    if (s.value("lap_time_s", nlohmann::json()).is_number()) {
      text += ": " + fixed(s.at("lap_time_s").get<double>(), 4) + " s";
    } else {
      text += ": " + s.value("status", std::string("failed"));
    }
    return text;
  }
  if (data.contains("reason") && data.at("reason").is_string()) {
    return event + ": " + data.at("reason").get<std::string>();
  }
  return event;
}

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
  // A job that has ended is its outcome: there is nothing to follow.
  const nlohmann::json before = client.getJson(job_path);
  if (isFinal(before.at("state").get<std::string>())) return before;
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
