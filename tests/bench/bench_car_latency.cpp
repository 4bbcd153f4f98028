// End-to-end latency of the car binary per message: a recorded state stream (the closed-loop
// simulator's log, `pitwall sim --out LOG.csv`) is written to a running `mpc-curv` one NDJSON line
// at a time over a pipe; the clock runs from writing the line to reading its command line back, so
// it covers read, parse, control and write. The stream starts once mpc-curv has said it is ready.
// Prints one JSON line: messages, first_ms, latency_ms median / p99 / max over every reply (the
// first included); mpc-curv's stderr (its ready line and statistics) goes to LOG.car.stderr.
//   build/bin/bench_car_latency --car build/bin/mpc-curv --track TRACK --raceline LINE --log
//   LOG.csv
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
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

// Reads up to and including the next '\n' (buffered; `pending` keeps what came after it).
bool readLine(int fd, std::string& pending) {
  char buffer[4096];
  while (pending.find('\n') == std::string::npos) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    pending.append(buffer, static_cast<std::size_t>(n));
  }
  pending.erase(0, pending.find('\n') + 1);
  return true;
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
  std::string car, track_path, raceline, log_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--car") car = argv[i + 1];
    if (a == "--track") track_path = argv[i + 1];
    if (a == "--raceline") raceline = argv[i + 1];
    if (a == "--log") log_path = argv[i + 1];
  }
  if (car.empty() || track_path.empty() || raceline.empty() || log_path.empty()) {
    std::cerr
        << "usage: bench_car_latency --car MPC_CURV --track TRACK --raceline LINE --log LOG\n";
    return 2;
  }
  const pitwall::Track track = pitwall::Track::fromSource(pitwall::loadTrackFile(track_path));
  const std::vector<std::string> lines = stateLines(log_path, track);

  int to_car[2], from_car[2];
  if (pipe(to_car) != 0 || pipe(from_car) != 0) return 1;
  const std::string stderr_path = log_path + ".car.stderr";
  const pid_t child = fork();
  if (child == 0) {
    dup2(to_car[0], STDIN_FILENO);
    dup2(from_car[1], STDOUT_FILENO);
    if (FILE* err = std::fopen(stderr_path.c_str(), "w")) dup2(fileno(err), STDERR_FILENO);
    close(to_car[1]);
    close(from_car[0]);
    execl(car.c_str(), car.c_str(), "--track", track_path.c_str(), "--raceline", raceline.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(to_car[0]);
  close(from_car[1]);
  if (!waitForReady(stderr_path, 120.0)) {
    std::cerr << "bench_car_latency: no ready line from the car binary (see " << stderr_path
              << ")\n";
    close(to_car[1]);
    close(from_car[0]);
    waitpid(child, nullptr, 0);
    return 1;
  }

  using Clock = std::chrono::steady_clock;
  std::vector<double> latency_ms;
  latency_ms.reserve(lines.size());
  std::string pending;
  for (const std::string& line : lines) {
    const Clock::time_point start = Clock::now();
    if (!writeAll(to_car[1], line) || !readLine(from_car[0], pending)) break;
    latency_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  close(to_car[1]);
  close(from_car[0]);
  int status = 0;
  waitpid(child, &status, 0);

  nlohmann::json row = {
      {"log", log_path}, {"messages", lines.size()}, {"answered", latency_ms.size()}};
  // Every reply counts, the first too (mpc-curv builds its first plan before it says ready); the
  // first is also reported on its own.
  if (!latency_ms.empty()) row["first_ms"] = latency_ms.front();
  if (!latency_ms.empty()) {
    std::vector<double> sorted(latency_ms.begin(), latency_ms.end());
    std::sort(sorted.begin(), sorted.end());
    const pitwall::SolveTimeStats stats = pitwall::summarizeSolveTimes(sorted);
    row["latency_ms"] = {{"median", stats.median_ms}, {"p99", stats.p99_ms}, {"max", stats.max_ms}};
    row["over_25ms"] =
        std::count_if(sorted.begin(), sorted.end(), [](double ms) { return ms > 25.0; });
  }
  std::cout << row.dump() << std::endl;
  return latency_ms.size() == lines.size() ? 0 : 1;
}
