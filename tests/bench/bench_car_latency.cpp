// End-to-end latency of the car binary per message: a recorded state stream (the closed-loop
// simulator's log, `pitwall sim --out LOG.csv`) is written to a running `mpc-curv` one NDJSON line
// at a time over a pipe; the clock runs from writing the line to reading its command line back, so
// it covers read, parse, control and write. The stream starts once mpc-curv has said it is ready.
// Prints one JSON line: messages, first_ms, latency_ms median / p99 / max over every reply (the
// first included), and the same of the `solve_ms` mpc-curv puts in its replies (its own work,
// apart from pipes and scheduling); mpc-curv's stderr (its ready line and statistics) goes to
// LOG.car.stderr. By default each line is written as soon as the previous reply is read; with
// --period-ms P one line is written every P ms, as a car sends its state once per control period,
// so mpc-curv sleeps between messages as it does on a car (and every reply follows a wake-up).
//   build/bin/bench_car_latency --car build/bin/mpc-curv --track TRACK --raceline LINE --log
//   LOG.csv [--period-ms 25] [-- MPC_CURV_OPTION...]   (e.g. -- --realtime 50 --cpu 1)
#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/sim/solve_time_stats.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"

namespace {

// The simulator log's rows as mpc-curv's live NDJSON (psi = heading of the centre line at s + mu,
// which is where the simulator measures s and mu).
std::vector<std::string> stateLines(const std::string& log_path, const pitwall::Track& track) {
  std::ifstream in(log_path);
  std::string header;
  if (!in || !std::getline(in, header)) throw std::runtime_error("cannot read " + log_path);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string name; std::getline(hs, name, ',');) names.push_back(name);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error(log_path + ": no column " + name);
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t t = column("time_s"), s = column("s_m"), mu = column("mu_rad"),
                    vx = column("vx_mps"), vy = column("vy_mps"), r = column("r_radps"),
                    delta = column("delta_rad"), T = column("T"), x = column("x_m"),
                    y = column("y_m");
  std::vector<std::string> lines;
  for (std::string row; std::getline(in, row);) {
    std::vector<double> v;
    std::stringstream rs(row);
    for (std::string cell; std::getline(rs, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() < names.size()) continue;
    const nlohmann::json state = {
        {"t", v[t]},   {"x", v[x]},   {"y", v[y]}, {"psi", track.heading(v[s]) + v[mu]},
        {"vx", v[vx]}, {"vy", v[vy]}, {"r", v[r]}, {"delta", v[delta]},
        {"T", v[T]}};
    lines.push_back(state.dump() + "\n");
  }
  return lines;
}

bool writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads up to and including the next '\n' into `line` (buffered; `pending` keeps what came after
// it).
bool readLine(int fd, std::string& pending, std::string& line) {
  char buffer[4096];
  while (pending.find('\n') == std::string::npos) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    pending.append(buffer, static_cast<std::size_t>(n));
  }
  const std::size_t end = pending.find('\n') + 1;
  line.assign(pending, 0, end);
  pending.erase(0, end);
  return true;
}

// The controller's own time for one reply (its `solve_ms`), NaN when the reply has none.
double replySolveMs(const std::string& reply) {
  const nlohmann::json command = nlohmann::json::parse(reply, nullptr, false);
  if (command.is_discarded() || !command.contains("solve_ms") || !command["solve_ms"].is_number()) {
    return std::nan("");
  }
  return command["solve_ms"].get<double>();
}

nlohmann::json summary(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  const pitwall::SolveTimeStats stats = pitwall::summarizeSolveTimes(ms);
  return {{"median", stats.median_ms}, {"p99", stats.p99_ms}, {"max", stats.max_ms}};
}

// Waits until the car binary's stderr (a file) holds its ready line: a car streams once the
// binary is ready, so its start-up (loading, the first plan) is not a reply.
bool waitForReady(const std::string& stderr_path, double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(stderr_path);
    for (std::string line; std::getline(in, line);) {
      if (line.find("\"event\":\"ready\"") != std::string::npos) return true;
    }
    usleep(5000);
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::string car, track_path, raceline, log_path, load_line;
  double period_ms = 0.0;
  long long load_at = -1;  // with --load-line: before which message the load_line line goes
  // Everything after "--" goes to mpc-curv as it is (--realtime 50 --cpu 1, --actuator rates).
  std::vector<std::string> car_args;
  int own_args = argc;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--") {
      own_args = i;
      car_args.assign(argv + i + 1, argv + argc);
      break;
    }
  }
  for (int i = 1; i + 1 < own_args; i += 2) {
    const std::string a = argv[i];
    if (a == "--car") car = argv[i + 1];
    if (a == "--track") track_path = argv[i + 1];
    if (a == "--raceline") raceline = argv[i + 1];
    if (a == "--log") log_path = argv[i + 1];
    if (a == "--period-ms") period_ms = std::atof(argv[i + 1]);
    if (a == "--load-line") load_line = argv[i + 1];
    if (a == "--load-at") load_at = std::atoll(argv[i + 1]);
  }
  if (car.empty() || track_path.empty() || raceline.empty() || log_path.empty() ||
      !(period_ms >= 0.0 && period_ms <= 1000.0)) {
    std::cerr
        << "usage: bench_car_latency --car MPC_CURV --track TRACK --raceline LINE --log LOG"
           " [--period-ms P, 0-1000] [--load-line FILE --load-at K] [-- MPC_CURV_OPTION...]\n";
    return 2;
  }
  const pitwall::Track track = pitwall::Track::fromSource(pitwall::loadTrackFile(track_path));
  const std::vector<std::string> lines = stateLines(log_path, track);

  int to_car[2], from_car[2];
  if (pipe(to_car) != 0 || pipe(from_car) != 0) return 1;
  const std::string stderr_path = log_path + ".car.stderr";
  // Truncated here, before the fork: truncated in the child, the previous run's ready line could
  // still be in the file when the parent first looks, and the stream would start while mpc-curv
  // was still loading (a first reply of 25-60 ms that was its start-up).
  const int err_fd = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (err_fd < 0) {
    std::cerr << "bench_car_latency: cannot write " << stderr_path << "\n";
    return 1;
  }
  const pid_t child = fork();
  if (child == 0) {
    dup2(to_car[0], STDIN_FILENO);
    dup2(from_car[1], STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    close(err_fd);
    close(to_car[1]);
    close(from_car[0]);
    std::vector<std::string> args = {car, "--track", track_path, "--raceline", raceline};
    args.insert(args.end(), car_args.begin(), car_args.end());
    std::vector<char*> argv_car;
    for (std::string& a : args) argv_car.push_back(a.data());
    argv_car.push_back(nullptr);
    execv(car.c_str(), argv_car.data());
    _exit(127);
  }
  close(to_car[0]);
  close(from_car[1]);
  close(err_fd);
  if (!waitForReady(stderr_path, 120.0)) {
    std::cerr << "bench_car_latency: no ready line from the car binary (see " << stderr_path
              << ")\n";
    close(to_car[1]);
    close(from_car[0]);
    waitpid(child, nullptr, 0);
    return 1;
  }

  using Clock = std::chrono::steady_clock;
  std::vector<double> latency_ms, solve_ms;
  latency_ms.reserve(lines.size());
  solve_ms.reserve(lines.size());
  std::string pending, reply;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double, std::milli>(period_ms));
  Clock::time_point next_write = Clock::now();
  // With --load-line: the load_line line is written right before message K (the worst moment: a
  // loop that read the line first makes that state wait for it), and its reply is not waited
  // for; the states go on at their pace. Its reply is a line with a "type", skipped while waiting
  // for a command.
  double load_reply_ms = std::nan("");
  std::vector<double> after_load_ms;  // the latencies of the 8 messages after the load_line
  Clock::time_point load_start;
  bool load_sent = false;
  bool load_answered = false;
  const auto readCommand = [&](std::string& out) {
    for (;;) {
      if (!readLine(from_car[0], pending, out)) return false;
      if (out.find("\"type\":\"line_") == std::string::npos) return true;
      load_reply_ms = std::chrono::duration<double, std::milli>(Clock::now() - load_start).count();
      load_answered = true;
    }
  };
  long long index = 0;
  for (const std::string& line : lines) {
    if (period_ms > 0.0) {
      std::this_thread::sleep_until(next_write);
      next_write += period;
    }
    if (!load_line.empty() && index == load_at) {
      const std::string request = "{\"type\":\"load_line\",\"path\":\"" + load_line + "\"}\n";
      load_start = Clock::now();
      if (!writeAll(to_car[1], request)) break;
      load_sent = true;
    }
    const Clock::time_point start = Clock::now();
    if (!writeAll(to_car[1], line) || !readCommand(reply)) break;
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    latency_ms.push_back(ms);
    if (load_sent && index < load_at + 8) after_load_ms.push_back(ms);
    const double solve = replySolveMs(reply);
    if (std::isfinite(solve)) solve_ms.push_back(solve);
    ++index;
  }
  close(to_car[1]);
  // A load reply that came after the last command is still on its way: read to the end for it.
  if (load_sent && !load_answered) {
    std::string rest;
    while (readCommand(rest)) {
    }
  }

  nlohmann::json row = {{"log", log_path},
                         {"period_ms", period_ms},
                         {"messages", lines.size()},
                         {"answered", latency_ms.size()}};
  // Every reply counts, the first too (mpc-curv builds its first plan before it says ready); the
  // first is also reported on its own.
  if (!latency_ms.empty()) {
    row["first_ms"] = latency_ms.front();
    row["latency_ms"] = summary(latency_ms);
    row["over_25ms"] =
        std::count_if(latency_ms.begin(), latency_ms.end(), [](double ms) { return ms > 25.0; });
  }
  if (!solve_ms.empty()) {
    row["first_solve_ms"] = solve_ms.front();
    row["solve_ms"] = summary(solve_ms);
  }
  if (load_sent) {
    row["load_reply_ms"] =
        std::isfinite(load_reply_ms) ? nlohmann::json(load_reply_ms) : nlohmann::json();
    row["after_load_ms"] = after_load_ms;
  }
  close(from_car[0]);
  waitpid(child, nullptr, 0);
  std::cout << row.dump() << std::endl;
  return latency_ms.size() == lines.size() ? 0 : 1;
}
