// End-to-end test of the built mpc-curv binary on a recorded state stream (docs/car.md).
//   car_stream_test --binary MPC_CURV --track TRACK --raceline TUM_FILE --workdir DIR
//                   --scenario clean|faults|replay|replay_faults|csv|simlog|rest|rest_right_edge
// Writes a stream of states on the race line (40 Hz, the line's own speed, from its start), runs
// the binary on it, and checks one command per input line with the expected mode, the value
// boxes, the error messages on stderr and the closing statistics line. Exit 0 = pass.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/raceline/race_line_file.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace {

using pitwall::RaceLine;
using pitwall::VehicleParams;

constexpr double kDt = 0.025;
constexpr int kStates = 40;

struct Line {
  std::string text;
  std::string expect_mode;  // "mpc" or "stop"
  std::string field;        // for a malformed line: the field stderr must name
};

int g_failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    ++g_failures;
    std::cerr << "FAIL: " << what << "\n";
  }
}

double interpolate(const std::vector<double>& s, const std::vector<double>& v, double sq) {
  std::size_t i = 0;
  while (i + 2 < s.size() && s[i + 1] < sq) ++i;
  const double a = (sq - s[i]) / (s[i + 1] - s[i]);
  return v[i] + a * (v[i + 1] - v[i]);
}

double interpolateAngle(const std::vector<double>& s, const std::vector<double>& psi, double sq) {
  std::size_t i = 0;
  while (i + 2 < s.size() && s[i + 1] < sq) ++i;
  const double a = (sq - s[i]) / (s[i + 1] - s[i]);
  const double d = std::atan2(std::sin(psi[i + 1] - psi[i]), std::cos(psi[i + 1] - psi[i]));
  return psi[i] + a * d;
}

// Ideal estimates along the race line: on the line, tangent heading, the line's speed, yaw rate
// kappa v, kinematic steering, and the throttle that gives the line's acceleration.
struct Sample {
  double t, s, x, y, psi, vx, vy, r, delta, T;
};

std::vector<Sample> samplesOnLine(const RaceLine& line, const VehicleParams& v, int count) {
  std::vector<Sample> out;
  double s = 0.0;
  for (int i = 0; i < count; ++i) {
    Sample p{};
    p.t = kDt * i;
    p.s = s;
    p.x = interpolate(line.s, line.x, s);
    p.y = interpolate(line.s, line.y, s);
    p.psi = interpolateAngle(line.s, line.psi, s);
    p.vx = interpolate(line.s, line.vx, s);
    const double kappa = interpolate(line.s, line.kappa, s);
    const double ax = interpolate(line.s, line.ax, s);
    p.vy = 0.0;
    p.r = kappa * p.vx;
    p.delta = std::atan(kappa * v.wheelbase());
    p.T = (v.mass * ax + v.rolling_resistance + v.drag_coefficient * p.vx * p.vx) / v.motor_force;
    p.T = std::fmin(std::fmax(p.T, v.throttle_min), v.throttle_max);
    out.push_back(p);
    s += p.vx * kDt;
  }
  return out;
}

std::string ndjson(const Sample& p) {
  nlohmann::ordered_json j;
  j["t"] = p.t;
  j["x"] = p.x;
  j["y"] = p.y;
  j["psi"] = p.psi;
  j["vx"] = p.vx;
  j["vy"] = p.vy;
  j["r"] = p.r;
  j["delta"] = p.delta;
  j["T"] = p.T;
  return j.dump();
}

std::vector<Line> cleanStream(const std::vector<Sample>& samples) {
  std::vector<Line> lines;
  for (const Sample& p : samples) lines.push_back({ndjson(p), "mpc", ""});
  return lines;
}

// The clean stream with every kind of bad line injected, and a gap.
std::vector<Line> faultyStream(const std::vector<Sample>& samples) {
  std::vector<Line> lines;
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    if (i >= 21 && i <= 25) continue;  // 20 -> 26: 150 ms without a state
    std::string mode = i == 26 ? "stop" : "mpc";
    lines.push_back({ndjson(samples[i]), mode, ""});
    if (i == 10) {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(ndjson(samples[i]));
      j["t"] = samples[i].t + 0.01;  // fresh times: only the content is wrong
      nlohmann::ordered_json missing = j;
      missing.erase("vy");
      nlohmann::ordered_json wrong_type = j;
      wrong_type["delta"] = "0.1";
      nlohmann::ordered_json null_value = j;
      null_value["psi"] = nullptr;
      std::string nan = j.dump();
      nan.replace(nan.find("\"vx\":") + 5, 1, "NaN,\"_\":");
      std::string overflow = j.dump();
      overflow.replace(overflow.find("\"x\":") + 4, 0, "1e999,\"_\":");
      lines.push_back({R"({"t":0.3,"x":1,"y")", "stop", ""});
      lines.push_back({missing.dump(), "stop", "vy"});
      lines.push_back({wrong_type.dump(), "stop", "delta"});
      lines.push_back({null_value.dump(), "stop", "psi"});
      lines.push_back({nan, "stop", ""});
      lines.push_back({overflow, "stop", ""});
      lines.push_back({"", "stop", ""});
      lines.push_back({"[1,2,3]", "stop", ""});
    }
    if (i == 15) lines.push_back({ndjson(samples[12]), "stop", ""});  // old state, out of order
  }
  return lines;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) lines.push_back(l);
  return lines;
}

void checkRun(const std::vector<Line>& input, const std::string& out_text,
              const std::string& err_text, const VehicleParams& v) {
  const auto out = splitLines(out_text);
  check(out.size() == input.size(), "one command per input line: " + std::to_string(out.size()) +
                                        " commands for " + std::to_string(input.size()) + " lines");
  long long expected_stops = 0;
  for (std::size_t i = 0; i < out.size() && i < input.size(); ++i) {
    nlohmann::json c;
    try {
      c = nlohmann::json::parse(out[i]);
    } catch (const std::exception& e) {
      check(false, "command " + std::to_string(i + 1) + " is not JSON: " + out[i]);
      continue;
    }
    const std::string where = "command " + std::to_string(i + 1) + " " + out[i];
    for (const char* key : {"t", "seq", "delta_cmd", "T_cmd", "steer_rate", "throttle_rate", "ok",
                            "mode", "solve_ms", "qp_iterations"}) {
      check(c.contains(key), where + ": no key " + key);
    }
    if (!c.contains("mode") || !c["delta_cmd"].is_number() || !c["T_cmd"].is_number()) continue;
    check(c["seq"] == static_cast<long long>(i + 1), where + ": seq");
    check(c["mode"] == input[i].expect_mode,
          where + ": mode should be " + input[i].expect_mode + " for input " + input[i].text);
    check(c["ok"] == (input[i].expect_mode == "mpc"), where + ": ok");
    const double delta = c["delta_cmd"].get<double>();
    const double T = c["T_cmd"].get<double>();
    check(std::abs(delta) <= v.steering_max + 1e-12, where + ": delta_cmd outside the box");
    check(T >= v.throttle_min - 1e-12 && T <= v.throttle_max + 1e-12,
          where + ": T_cmd outside the box");
    check(std::abs(c["steer_rate"].get<double>()) <= v.steering_rate_max + 1e-12,
          where + ": steer_rate outside the box");
    check(std::abs(c["throttle_rate"].get<double>()) <= v.throttle_rate_max + 1e-12,
          where + ": throttle_rate outside the box");
    if (input[i].expect_mode == "stop") {
      ++expected_stops;
      check(c["throttle_rate"].get<double>() < 0.0 || T == v.throttle_min,
            where + ": a stop must brake");
      check(c["solve_ms"] == 0, where + ": a stop has no solve");
      const std::string tag = "seq " + std::to_string(i + 1) + ": ";
      const auto at = err_text.find(tag);
      check(at != std::string::npos, where + ": no stderr message for it");
      if (at != std::string::npos && !input[i].field.empty()) {
        const std::string msg = err_text.substr(at, err_text.find('\n', at) - at);
        check(msg.find("'" + input[i].field + "'") != std::string::npos,
              where + ": stderr must name field " + input[i].field + ": " + msg);
      }
    } else if (input[i].expect_mode == "mpc") {
      check(c["solve_ms"].get<double>() > 0.0, where + ": no solve time");
      check(c["qp_iterations"].get<int>() > 0, where + ": no QP iterations");
      // t echoes the state's time
      const auto state = nlohmann::json::parse(input[i].text);
      check(std::abs(c["t"].get<double>() - state["t"].get<double>()) < 1e-9, where + ": t");
    }
  }
  // The last stderr line: the statistics.
  const auto err = splitLines(err_text);
  check(!err.empty(), "stderr is empty");
  if (err.empty()) return;
  nlohmann::json stats;
  try {
    stats = nlohmann::json::parse(err.back());
  } catch (const std::exception&) {
    check(false, "last stderr line is not JSON: " + err.back());
    return;
  }
  check(stats["event"] == "deadline_stats", "last stderr line is not the statistics");
  check(stats["steps"] == static_cast<long long>(input.size()), "stats steps");
  check(stats["stops"] == expected_stops, "stats stops: " + stats.dump());
  check(stats["fallbacks"] == 0, "stats fallbacks");
  check(stats["solve_ms"]["median"].is_number() && stats["solve_ms"]["p99"].is_number() &&
            stats["solve_ms"]["max"].is_number(),
        "stats solve_ms median/p99/max");
  check(stats["deadline_misses"].is_number_integer(), "stats deadline_misses");
  std::cout << "statistics: " << err.back() << "\n";
}

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

}  // namespace

int main(int argc, char** argv) {
  std::string binary, track, raceline, workdir, scenario;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--binary")
      binary = argv[i + 1];
    else if (a == "--track")
      track = argv[i + 1];
    else if (a == "--raceline")
      raceline = argv[i + 1];
    else if (a == "--workdir")
      workdir = argv[i + 1];
    else if (a == "--scenario")
      scenario = argv[i + 1];
  }
  if (binary.empty() || track.empty() || raceline.empty() || workdir.empty() || scenario.empty()) {
    std::cerr << "usage: car_stream_test --binary B --track T --raceline R --workdir D "
                 "--scenario S\n";
    return 2;
  }
  const RaceLine line = pitwall::loadRaceLineFile(raceline);
  const VehicleParams vehicle = pitwall::defaultVehicle();
  const std::vector<Sample> samples = samplesOnLine(line, vehicle, kStates);

  const bool faults = scenario == "faults" || scenario == "replay_faults";
  // A car on the grid: standing still on the race line's start (v = 0) for the whole stream.
  std::vector<Sample> standing;
  for (int i = 0; i < kStates; ++i) {
    Sample p{};
    p.t = kDt * i;
    p.x = line.x[0];
    p.y = line.y[0];
    p.psi = line.psi[0];
    standing.push_back(p);
  }
  // The same beside the right edge: the body on the edge of the controller's corridor (the
  // vehicle's edge margin inside the track's edge), aligned with the track, the line 1.6 m to its
  // left. The plan stood there until its rear corners followed the rear axle at low speed.
  const bool at_edge = scenario == "rest_right_edge";
  if (at_edge) {
    const pitwall::Track centre = pitwall::Track::fromSource(pitwall::loadTrackFile(track));
    const double s0 = centre.project(Eigen::Vector2d(line.x[0], line.y[0])).s;
    const double n = -(centre.widthRight(s0) - vehicle.edge_margin - 0.5 * vehicle.car_width);
    const Eigen::Vector2d p = centre.toCartesian(s0, n);
    for (Sample& q : standing) {
      q.x = p.x();
      q.y = p.y();
      q.psi = centre.heading(s0);
    }
  }
  const bool standing_still = scenario == "rest" || at_edge;
  const std::vector<Line> input = faults           ? faultyStream(samples)
                                  : standing_still ? cleanStream(standing)
                                                   : cleanStream(samples);
  const std::string base = workdir + "/" + scenario;
  const bool csv_input = scenario == "csv" || scenario == "simlog";
  const std::string in_path = base + (csv_input ? ".csv" : ".ndjson");
  std::string text;
  // The states the simlog describes, psi as the binary must rebuild it (heading(s) + mu).
  std::vector<Sample> simlog_states;
  if (scenario == "csv") {
    text = "time,s,n,mu,vx,vy,r,delta,T,x,y,psi\n";
    char buf[512];
    for (const Sample& p : samples) {
      std::snprintf(buf, sizeof buf,
                    "%.17g,%.17g,0,0,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.t, p.s,
                    p.vx, p.vy, p.r, p.delta, p.T, p.x, p.y, p.psi);
      text += buf;
    }
  } else if (scenario == "simlog") {
    // The simulator's log layout: curvilinear on the centre line, no psi.
    const pitwall::Track centre = pitwall::Track::fromSource(pitwall::loadTrackFile(track));
    text =
        "time_s,s_m,n_m,mu_rad,vx_mps,vy_mps,r_radps,delta_rad,T,steer_rate_radps,"
        "throttle_rate_ps,solve_time_ms,qp_iterations,max_slack,x_m,y_m\n";
    char buf[512];
    for (const Sample& p : samples) {
      const auto f = centre.project(Eigen::Vector2d(p.x, p.y));
      const double mu = std::remainder(p.psi - centre.heading(f.s), 2.0 * M_PI);
      simlog_states.push_back(p);
      simlog_states.back().psi = centre.heading(f.s) + mu;
      std::snprintf(buf, sizeof buf,
                    "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,0,0,0,0,%.17g,%.17g\n",
                    p.t, f.s, f.n, mu, p.vx, p.vy, p.r, p.delta, p.T, p.x, p.y);
      text += buf;
    }
  } else {
    for (const Line& l : input) text += l.text + "\n";
  }
  writeFile(in_path, text);

  std::string command =
      quote(binary) + " --track " + quote(track) + " --raceline " + quote(raceline);
  if (scenario == "clean" || scenario == "faults" || standing_still) {
    command += " < " + quote(in_path);
  } else {
    command += " --replay " + quote(in_path) + " --stats-every 20 < /dev/null";
  }
  command += " > " + quote(base + ".out") + " 2> " + quote(base + ".err");
  std::cout << command << "\n";
  const int rc = std::system(command.c_str());
  check(rc == 0, "exit status " + std::to_string(rc));
  const std::string err_text = readFile(base + ".err");
  checkRun(input, readFile(base + ".out"), err_text, vehicle);
  if (scenario == "simlog") {
    // psi rebuilt from s and mu must give the same commands as the NDJSON of the same states.
    // The same states bit for bit: the controller's warm-started, iteration-capped QPs turn a
    // rounding difference in psi (1e-16) into 1e-8 within 20 steps and 1e-2 within 40.
    std::string ndjson_text;
    for (const Line& l : cleanStream(simlog_states)) ndjson_text += l.text + "\n";
    writeFile(base + "_ref.ndjson", ndjson_text);
    const std::string ref = quote(binary) + " --track " + quote(track) + " --raceline " +
                            quote(raceline) + " --replay " + quote(base + "_ref.ndjson") + " > " +
                            quote(base + "_ref.out") + " 2> /dev/null";
    check(std::system(ref.c_str()) == 0, "reference run");
    const auto a = splitLines(readFile(base + ".out"));
    const auto b = splitLines(readFile(base + "_ref.out"));
    check(a.size() == b.size(), "simlog and NDJSON give as many commands");
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      const auto ca = nlohmann::json::parse(a[i]);
      const auto cb = nlohmann::json::parse(b[i]);
      check(std::abs(ca["delta_cmd"].get<double>() - cb["delta_cmd"].get<double>()) < 1e-12 &&
                std::abs(ca["T_cmd"].get<double>() - cb["T_cmd"].get<double>()) < 1e-12,
            "simlog command " + std::to_string(i + 1) + " differs: " + a[i] + " vs " + b[i]);
    }
  }
  if (standing_still) {
    // From v = 0 the controller drives off: it asks for throttle and its command builds up (the
    // stream stands still, so it asks again every period); before the low-speed branch every QP
    // failed here and the command was "fallback" for ever.
    const auto out = splitLines(readFile(base + ".out"));
    check(!out.empty() && nlohmann::json::parse(out.back())["T_cmd"].get<double>() > 0.2,
          "from rest the driver command must rise: " + (out.empty() ? "" : out.back()));
  }
  if (scenario == "replay" || scenario == "replay_faults" || csv_input) {
    int interim = 0;
    for (const auto& l : splitLines(err_text))
      interim += l.find("deadline_stats") != std::string::npos;
    check(interim >= 3, "--stats-every 20 should print interim statistics (got " +
                            std::to_string(interim) + " lines)");
  }
  if (g_failures > 0) {
    std::cerr << g_failures << " failure(s); stderr of the binary:\n" << err_text;
    return 1;
  }
  std::cout << "PASS " << scenario << ": " << input.size() << " lines\n";
  return 0;
}
