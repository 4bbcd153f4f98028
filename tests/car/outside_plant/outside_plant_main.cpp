// outside_plant: a car written outside the project, as the judge of the car binary. It starts the
// real `mpc-curv` as a child process and drives it through its NDJSON protocol exactly as a car
// would: one state per 25 ms period on its stdin, one command back on its stdout, the command
// applied through the car's actuators (angle and torque targets, or integrated rates), the car
// integrated at 1 ms. It times laps on the race line's start line, measures how far the body is
// past an edge of its own reading of the track file, and the zigzag of the commands. A standing
// start may be beside an edge instead of on the line (--start-beside): the grid box nearest the
// line's start, aligned with the edge, the body --start-clearance inside it (default 0.10 m, the
// default car's edge margin: the edge of the controller's corridor).
//
//   outside_plant --controller MPC_CURV --track TRACK --raceline TUM_FILE --vehicle FILE
//                 [--wiring targets|rates] [--start flying|rest] [--laps K] [--grip G]
//                 [--start-beside left|right] [--start-clearance M]
//                 [--steering-lag S] [--dead-time S] [--motor-lag S] [--max-time S]
//                 [--end-excess M] [--log FILE.csv] [--controller-arg ARG]...
//                 [--expect-laps K] [--max-excess M] [--max-gap-pct P] [--max-zigzag RAD]
//                 [--load-line FILE [--load-after-lap K] [--expect-load loaded|rejected]
//                  [--load-by-signal] [--max-gap-pct-on-new-line P] [--last-lap-follows old|new]]
//                 [--max-speed-last-lap V] [--min-speed-last-lap V]
//
// --load-line: after lap K (default 1) the car sends {"type":"load_line","path":FILE} between two
// states, as a car's supervisor would between laps, and reads the reply. The laps up to K are
// judged against --raceline's LTO lap (--max-gap-pct), the laps after the next one (which has
// the change in it) against FILE's (--max-gap-pct-on-new-line). --last-lap-follows: over the last
// lap the body's mean distance from that line must be under half its mean distance from the
// other one. --load-by-signal: the controller runs on a copy of --raceline (LOG.line.tum), and
// the load replaces that copy with FILE (written to a temporary name, then renamed) and sends the
// controller SIGHUP instead of load_line, while the controller waits for its next state: its
// reply must come within 5 s, unasked for by any input line.
//
// The last line on stdout is one JSON object (status, laps, gaps, excess, zigzag, replies).
// Exit 0: ran and every --expect/--max check held; 1: a check failed (each is named on stderr);
// 2: usage; 3: a file could not be read or the controller could not be run.
//
// Everything here is independent of solver/: the car's model, its reading of the vehicle file,
// the track's edges and the lap timing are this directory's own.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/car/outside_plant/actuators.hpp"
#include "tests/car/outside_plant/car_parameters.hpp"
#include "tests/car/outside_plant/child_process.hpp"
#include "tests/car/outside_plant/double_track_car.hpp"
#include "tests/car/outside_plant/race_line_start.hpp"
#include "tests/car/outside_plant/reply_stats.hpp"
#include "tests/car/outside_plant/track_edges.hpp"

namespace {

using namespace outside;

constexpr double kPeriod = 0.025;  // the controller's 40 Hz
constexpr double kStep = 0.001;    // the car's integration step
constexpr int kStepsPerPeriod = 25;
constexpr double kGateHalfWidthM = 20.0;  // the start line's reach either side of the line
constexpr double kStalledAfterS = 15.0;   // no progress for this long ends the run

struct Options {
  std::string controller, track, raceline, vehicle, log;
  std::vector<std::string> controller_args;
  Wiring wiring = Wiring::Targets;
  bool rest = false;
  int beside = 0;  // a standing start beside the edge: +1 right, -1 left, 0 on the line
  double start_clearance_m = 0.10;
  int laps = 2;
  CarSettings car;
  double dead_time_s = 0.025;
  double max_time_s = 0.0;  // 0: from the LTO lap
  double end_excess_m = 1.0;
  std::optional<int> expect_laps;
  std::optional<double> max_excess_m, max_gap_pct, max_zigzag_rad;
  std::string load_line;
  int load_after_lap = 1;
  std::string expect_load;  // "loaded" | "rejected" | "" (no check)
  bool load_by_signal = false;
  std::optional<double> max_gap_pct_on_new_line, max_speed_last_lap, min_speed_last_lap;
  std::string last_lap_follows;  // "old" | "new" | "" (no check)
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double numberOf(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v)) {
    throw UsageError(option + " needs a number, got '" + text + "'");
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--controller")
      o.controller = value();
    else if (a == "--track")
      o.track = value();
    else if (a == "--raceline")
      o.raceline = value();
    else if (a == "--vehicle")
      o.vehicle = value();
    else if (a == "--log")
      o.log = value();
    else if (a == "--controller-arg")
      o.controller_args.push_back(value());
    else if (a == "--wiring") {
      const std::string w = value();
      if (w != "targets" && w != "rates") throw UsageError("--wiring must be targets or rates");
      o.wiring = w == "targets" ? Wiring::Targets : Wiring::Rates;
    } else if (a == "--start") {
      const std::string s = value();
      if (s != "flying" && s != "rest") throw UsageError("--start must be flying or rest");
      o.rest = s == "rest";
    } else if (a == "--start-beside") {
      const std::string e = value();
      if (e != "left" && e != "right") throw UsageError("--start-beside must be left or right");
      o.beside = e == "right" ? 1 : -1;
    } else if (a == "--start-clearance")
      o.start_clearance_m = numberOf(a, value());
    else if (a == "--laps")
      o.laps = static_cast<int>(numberOf(a, value()));
    else if (a == "--grip")
      o.car.grip = numberOf(a, value());
    else if (a == "--steering-lag")
      o.car.steering_lag_s = numberOf(a, value());
    else if (a == "--motor-lag")
      o.car.motor_lag_s = numberOf(a, value());
    else if (a == "--dead-time")
      o.dead_time_s = numberOf(a, value());
    else if (a == "--max-time")
      o.max_time_s = numberOf(a, value());
    else if (a == "--end-excess")
      o.end_excess_m = numberOf(a, value());
    else if (a == "--expect-laps")
      o.expect_laps = static_cast<int>(numberOf(a, value()));
    else if (a == "--max-excess")
      o.max_excess_m = numberOf(a, value());
    else if (a == "--max-gap-pct")
      o.max_gap_pct = numberOf(a, value());
    else if (a == "--max-zigzag")
      o.max_zigzag_rad = numberOf(a, value());
    else if (a == "--load-line")
      o.load_line = value();
    else if (a == "--load-by-signal")
      o.load_by_signal = true;
    else if (a == "--load-after-lap")
      o.load_after_lap = static_cast<int>(numberOf(a, value()));
    else if (a == "--expect-load") {
      o.expect_load = value();
      if (o.expect_load != "loaded" && o.expect_load != "rejected") {
        throw UsageError("--expect-load must be loaded or rejected");
      }
    } else if (a == "--max-gap-pct-on-new-line")
      o.max_gap_pct_on_new_line = numberOf(a, value());
    else if (a == "--last-lap-follows") {
      o.last_lap_follows = value();
      if (o.last_lap_follows != "old" && o.last_lap_follows != "new") {
        throw UsageError("--last-lap-follows must be old or new");
      }
    } else if (a == "--max-speed-last-lap")
      o.max_speed_last_lap = numberOf(a, value());
    else if (a == "--min-speed-last-lap")
      o.min_speed_last_lap = numberOf(a, value());
    else
      throw UsageError("unknown option '" + a + "'");
  }
  if (o.controller.empty() || o.track.empty() || o.raceline.empty() || o.vehicle.empty()) {
    throw UsageError("--controller, --track, --raceline and --vehicle are required");
  }
  if (o.laps < 1 || o.laps > 50) throw UsageError("--laps must be in [1, 50]");
  if (!o.load_line.empty() && (o.load_after_lap < 1 || o.load_after_lap >= o.laps)) {
    throw UsageError("--load-after-lap must be at least 1 and below --laps");
  }
  if (o.load_by_signal && o.load_line.empty()) {
    throw UsageError("--load-by-signal needs --load-line");
  }
  if (o.beside != 0 && !o.rest) throw UsageError("--start-beside needs --start rest");
  if (o.start_clearance_m < 0.0) throw UsageError("--start-clearance must be >= 0");
  if (!(o.car.grip > 0.0) || o.car.steering_lag_s < 0.0 || o.car.motor_lag_s < 0.0 ||
      o.dead_time_s < 0.0 || o.dead_time_s > 1.0) {
    throw UsageError("--grip must be > 0, the lags and the dead time in [0, 1] s");
  }
  return o;
}

std::string stateLine(double t, const CarState& x, double reported_T) {
  nlohmann::ordered_json j;
  j["t"] = t;
  j["x"] = x.X;
  j["y"] = x.Y;
  j["psi"] = x.psi;
  j["vx"] = x.vx;
  j["vy"] = x.vy;
  j["r"] = x.r;
  j["delta"] = x.delta;
  j["T"] = reported_T;
  return j.dump();
}

// Waits until the controller's stderr holds its ready line: a car starts streaming once the
// controller says it is ready, so start-up is not counted as the first reply.
void waitForReady(const std::string& stderr_path, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(stderr_path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("\"event\":\"ready\"") != std::string::npos) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  throw std::runtime_error("the controller did not say it is ready (see " + stderr_path + ")");
}

// Puts a car at rest beside `edge` (the right one: side +1, the left: -1) next to where it is:
// aligned with the edge's nearest segment, its outline `clearance` inside the edge.
void placeBesideEdge(CarState& x, const Edge& edge, int side, double clearance,
                     const CarParameters& car) {
  const Point p{x.X, x.Y};
  const auto& points = edge.points();
  const int i = edge.nearest(p).segment;
  const Point a = points[static_cast<std::size_t>(i)];
  const Point b = points[static_cast<std::size_t>((i + 1) % edge.size())];
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double dx = (b.x - a.x) / length;
  const double dy = (b.y - a.y) / length;
  const double t = std::clamp((p.x - a.x) * dx + (p.y - a.y) * dy, 0.0, length);
  // Into the track: left of the right edge's direction, right of the left edge's.
  const double inset = clearance + 0.5 * car.width;
  x.X = a.x + t * dx - side * dy * inset;
  x.Y = a.y + t * dy + side * dx * inset;
  x.psi = std::atan2(dy, dx);
}

// Copies `from` over `to` through a temporary name and rename(2), as a car's supervisor replaces
// the file a running controller reads: it never sees half a file.
void copyFileAtomically(const std::string& from, const std::string& to) {
  const std::string tmp = to + ".tmp";
  {
    std::ifstream in(from, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + from);
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << in.rdbuf();
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), to.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp);
}

struct LapLine {
  Point origin;
  double tx, ty;  // unit direction of the race line at its start
  double along(const Point& p) const { return (p.x - origin.x) * tx + (p.y - origin.y) * ty; }
  double across(const Point& p) const { return -(p.x - origin.x) * ty + (p.y - origin.y) * tx; }
};

int run(const Options& o) {
  const CarParameters car = readCarParameters(o.vehicle);
  const TrackEdges edges = TrackEdges::fromFile(o.track);
  const RaceLineStart line = readRaceLineStart(o.raceline);
  const DoubleTrackCar model(car, o.car);
  ActuatorInputs actuators(car, o.wiring, o.dead_time_s, kStep);
  EdgeTracker tracker(edges);

  CarState x;
  x.X = line.position.x;
  x.Y = line.position.y;
  x.psi = line.heading;
  if (!o.rest) {
    x.vx = line.speed;
    x.r = line.speed * line.curvature;
    x.delta = std::clamp(std::atan(car.wheelbase() * line.curvature), -car.steering_max,
                         car.steering_max);
    x.T = std::clamp((car.rolling_resistance + car.drag * x.vx * x.vx) / car.motor_force,
                     car.throttle_min, car.throttle_max);
    x.ay = x.vx * x.r;
  }
  if (o.beside != 0) {
    placeBesideEdge(x, o.beside > 0 ? edges.right() : edges.left(), o.beside, o.start_clearance_m,
                    car);
  }
  actuators.reset(x.delta, x.T);
  // Where the body starts: < 0, that far inside the edges (-clearance beside an edge).
  double start_excess = 0.0;
  {
    const auto c = model.corners(x);
    const Point corners[4] = {{c[0], c[1]}, {c[2], c[3]}, {c[4], c[5]}, {c[6], c[7]}};
    start_excess = tracker.excess({x.X, x.Y}, corners, 4);
  }

  const std::string stderr_path =
      (o.log.empty() ? std::string("outside_plant") : o.log) + ".controller.stderr";
  // With --load-by-signal the controller's line file is a copy that the load replaces.
  const std::string controller_line =
      o.load_by_signal ? (o.log.empty() ? std::string("outside_plant") : o.log) + ".line.tum"
                       : o.raceline;
  if (o.load_by_signal) copyFileAtomically(o.raceline, controller_line);
  std::vector<std::string> argv = {o.controller,    "--track",   o.track,  "--raceline",
                                   controller_line, "--vehicle", o.vehicle};
  argv.insert(argv.end(), o.controller_args.begin(), o.controller_args.end());
  ChildProcess child(argv, stderr_path);
  waitForReady(stderr_path, 120.0);

  std::ofstream log;
  if (!o.log.empty()) {
    log.open(o.log);
    log << "t,X,Y,psi,vx,vy,r,delta,T_motor,T_reported,delta_cmd,T_cmd,steer_rate,"
           "throttle_rate,mode,solve_ms,reply_ms,excess_m\n";
  }

  const double lto = line.lto_lap_s > 0.0 ? line.lto_lap_s : line.length / 10.0;
  const double max_time = o.max_time_s > 0.0 ? o.max_time_s : 3.0 * lto * o.laps + 30.0;
  const LapLine gate{line.position, std::cos(line.heading), std::sin(line.heading)};

  ReplyStats replies;
  std::vector<double> laps;
  std::string status = "time_limit";
  double time = 0.0;
  double lap_start = 0.0;
  double travelled = 0.0;  // since the last start-line crossing [m]
  double max_excess = -1e9;
  double first_off_time = -1.0;
  Point first_off{};
  double last_progress_time = 0.0;
  double progress_mark = 0.0;
  double distance = 0.0;
  std::string child_error;

  // The line load: sent once, in the first period after lap `load_after_lap` ends.
  nlohmann::json load_reply;
  double load_reply_ms = 0.0;
  bool load_sent = false;
  std::size_t laps_at_load = 0;
  std::vector<double> lap_max_speed;
  double lap_speed = 0.0;  // the largest v_x of the lap under way
  // The loaded file's line, and the body's summed distance from either line over the lap under
  // way, sampled once a period.
  std::optional<RaceLineStart> new_line_file;
  if (!o.load_line.empty() && !o.last_lap_follows.empty()) {
    new_line_file = readRaceLineStart(o.load_line);
  }
  double lap_distance_old = 0.0, lap_distance_new = 0.0;
  int lap_distance_samples = 0;
  double last_lap_distance_old = -1.0, last_lap_distance_new = -1.0;

  for (long k = 0; time < max_time - 1e-9; ++k) {
    if (!o.load_line.empty() && !load_sent && static_cast<int>(laps.size()) >= o.load_after_lap) {
      load_sent = true;
      const auto asked = std::chrono::steady_clock::now();
      try {
        if (o.load_by_signal) {
          copyFileAtomically(o.load_line, controller_line);
          child.sendSignal(SIGHUP);
          load_reply = nlohmann::json::parse(child.readLine(5.0));
        } else {
          child.writeLine(nlohmann::json{{"type", "load_line"}, {"path", o.load_line}}.dump());
          load_reply = nlohmann::json::parse(child.readLine(30.0));
        }
      } catch (const std::exception& e) {
        child_error = std::string(o.load_by_signal ? "SIGHUP: " : "load_line: ") + e.what();
        status = "controller_failed";
        break;
      }
      load_reply_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - asked)
              .count();
      laps_at_load = laps.size();
    }
    if (new_line_file) {
      lap_distance_old += line.distanceTo({x.X, x.Y});
      lap_distance_new += new_line_file->distanceTo({x.X, x.Y});
      ++lap_distance_samples;
    }
    const double reported_T = actuators.throttleSetPoint();
    const auto sent = std::chrono::steady_clock::now();
    nlohmann::json reply;
    try {
      child.writeLine(stateLine(time, x, reported_T));
      reply = nlohmann::json::parse(child.readLine(30.0));
    } catch (const std::exception& e) {
      child_error = e.what();
      status = "controller_failed";
      break;
    }
    const double reply_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count();
    Command cmd;
    cmd.delta_cmd = reply.value("delta_cmd", 0.0);
    cmd.T_cmd = reply.value("T_cmd", 0.0);
    cmd.steer_rate = reply.value("steer_rate", 0.0);
    cmd.throttle_rate = reply.value("throttle_rate", 0.0);
    const std::string mode = reply.value("mode", std::string("?"));
    replies.add(cmd, mode, reply.value("solve_ms", 0.0), reply_ms);
    actuators.command(cmd);
    if (log.is_open()) {
      log << time << ',' << x.X << ',' << x.Y << ',' << x.psi << ',' << x.vx << ',' << x.vy << ','
          << x.r << ',' << x.delta << ',' << x.T << ',' << reported_T << ',' << cmd.delta_cmd << ','
          << cmd.T_cmd << ',' << cmd.steer_rate << ',' << cmd.throttle_rate << ',' << mode << ','
          << reply.value("solve_ms", 0.0) << ',' << reply_ms << ',' << max_excess << '\n';
    }

    bool ended = false;
    for (int i = 0; i < kStepsPerPeriod && !ended; ++i) {
      actuators.step();
      const Point before{x.X, x.Y};
      model.step(x, {actuators.steeringTarget(), actuators.throttleTarget()}, kStep);
      time = static_cast<double>(k * kStepsPerPeriod + i + 1) * kStep;
      const Point now{x.X, x.Y};
      lap_speed = std::max(lap_speed, x.vx);
      const double moved = std::hypot(now.x - before.x, now.y - before.y);
      travelled += moved;
      distance += moved;
      if (!std::isfinite(x.X) || !std::isfinite(x.vx) || !std::isfinite(x.r)) {
        status = "plant_non_finite";
        ended = true;
        break;
      }
      const auto c = model.corners(x);
      const Point corners[4] = {{c[0], c[1]}, {c[2], c[3]}, {c[4], c[5]}, {c[6], c[7]}};
      const double excess = tracker.excess(now, corners, 4);
      max_excess = std::max(max_excess, excess);
      if (excess > 0.1 && first_off_time < 0.0) {
        first_off_time = time;
        first_off = now;
      }
      if (excess > o.end_excess_m) {
        status = "off_track";
        ended = true;
        break;
      }
      const double a0 = gate.along(before);
      const double a1 = gate.along(now);
      if (a0 < 0.0 && a1 >= 0.0 && std::abs(gate.across(now)) < kGateHalfWidthM &&
          travelled > 0.5 * line.length) {
        const double crossing = time - kStep * a1 / (a1 - a0);
        laps.push_back(crossing - lap_start);
        lap_max_speed.push_back(lap_speed);
        lap_speed = 0.0;
        if (lap_distance_samples > 0) {
          last_lap_distance_old = lap_distance_old / lap_distance_samples;
          last_lap_distance_new = lap_distance_new / lap_distance_samples;
        }
        lap_distance_old = lap_distance_new = 0.0;
        lap_distance_samples = 0;
        lap_start = crossing;
        travelled = 0.0;
        if (static_cast<int>(laps.size()) >= o.laps) {
          status = "completed";
          ended = true;
        }
      }
      if (distance > progress_mark + 1.0) {
        progress_mark = distance;
        last_progress_time = time;
      } else if (time - last_progress_time > kStalledAfterS) {
        status = "stalled";
        ended = true;
      }
    }
    if (ended) break;
  }
  const int exit_status = child.finish(10.0);

  nlohmann::ordered_json out;
  out["status"] = status;
  out["wiring"] = o.wiring == Wiring::Targets ? "targets" : "rates";
  out["start"] = o.rest ? "rest" : "flying";
  if (o.beside != 0) out["start_beside"] = o.beside > 0 ? "right" : "left";
  out["start_excess_m"] = start_excess;
  out["grip"] = o.car.grip;
  out["steering_lag_s"] = o.car.steering_lag_s;
  out["dead_time_s"] = o.dead_time_s;
  out["track"] = o.track;
  out["lto_lap_s"] = line.lto_lap_s;
  out["lap_times_s"] = laps;
  nlohmann::json gaps = nlohmann::json::array();
  for (double lap : laps) gaps.push_back(line.lto_lap_s > 0.0 ? 100.0 * (lap / lto - 1.0) : 0.0);
  out["gaps_pct"] = gaps;
  out["lap_max_speed_mps"] = lap_max_speed;
  out["sim_time_s"] = time;
  out["max_excess_m"] = std::max(0.0, max_excess);
  out["first_off_time_s"] =
      first_off_time < 0.0 ? nlohmann::json() : nlohmann::json(first_off_time);
  if (first_off_time >= 0.0) out["first_off_xy"] = {first_off.x, first_off.y};
  replies.write(out);
  out["controller_exit"] = exit_status;
  if (!child_error.empty()) out["controller_error"] = child_error;

  std::vector<std::string> failed;
  // Flying laps: all of a flying start, the laps after the first of a standing start; those on
  // a line loaded later are judged against that line's LTO lap.
  const bool new_line = load_reply.is_object() && load_reply.value("type", "") == "line_loaded";
  // The lap under way at the load has the change in it: neither line's. A refused load changes
  // nothing: every lap is the old line's.
  const std::size_t old_line_laps = new_line ? laps_at_load : laps.size();
  const std::size_t new_line_from = laps_at_load + 1;
  double worst_gap = -1e9;
  for (std::size_t i = o.rest ? 1 : 0; i < std::min(laps.size(), old_line_laps); ++i) {
    worst_gap = std::max(worst_gap, 100.0 * (laps[i] / lto - 1.0));
  }
  if (!o.load_line.empty()) {
    out["line_load"] = load_reply;
    out["line_load_reply_ms"] = load_reply_ms;
    const std::string got = load_reply.is_object() ? load_reply.value("type", "?") : "none";
    if (o.load_by_signal && load_reply.is_object() &&
        (load_reply.value("signal", "") != "SIGHUP" ||
         load_reply.value("path", "") != controller_line)) {
      failed.push_back("line load: the reply does not answer SIGHUP for " + controller_line + ": " +
                       load_reply.dump());
    }
    if (!o.expect_load.empty() && got != "line_" + o.expect_load) {
      failed.push_back("line load: expected line_" + o.expect_load + ", got " + got + " " +
                       load_reply.dump());
    }
  }
  if (new_line) {
    const double new_lto = readRaceLineStart(o.load_line).lto_lap_s;
    double worst_new = -1e9;
    for (std::size_t i = new_line_from; i < laps.size(); ++i) {
      worst_new = std::max(worst_new, 100.0 * (laps[i] / new_lto - 1.0));
    }
    out["new_line_lto_lap_s"] = new_lto;
    out["laps_on_new_line"] = laps.size() > new_line_from ? laps.size() - new_line_from : 0;
    if (o.max_gap_pct_on_new_line && (worst_new < -1e8 || worst_new > *o.max_gap_pct_on_new_line)) {
      failed.push_back("gap on the loaded line " + std::to_string(worst_new) + "% > " +
                       std::to_string(*o.max_gap_pct_on_new_line) + "% (or no lap on it)");
    }
  }
  if (new_line_file) {
    out["last_lap_mean_distance_m"] = {{"old_line", last_lap_distance_old},
                                       {"new_line", last_lap_distance_new}};
    const bool follows_new =
        last_lap_distance_new >= 0.0 && last_lap_distance_new < 0.5 * last_lap_distance_old;
    const bool follows_old =
        last_lap_distance_old >= 0.0 && last_lap_distance_old < 0.5 * last_lap_distance_new;
    if ((o.last_lap_follows == "new" && !follows_new) ||
        (o.last_lap_follows == "old" && !follows_old)) {
      failed.push_back("the last lap does not follow the " + o.last_lap_follows +
                       " line: mean distance " + std::to_string(last_lap_distance_old) +
                       " m from the old, " + std::to_string(last_lap_distance_new) +
                       " m from the new");
    }
  }
  if (o.max_speed_last_lap || o.min_speed_last_lap) {
    const double v = lap_max_speed.empty() ? -1.0 : lap_max_speed.back();
    if (o.max_speed_last_lap && !(v >= 0.0 && v <= *o.max_speed_last_lap)) {
      failed.push_back("last lap's top speed " + std::to_string(v) + " m/s > " +
                       std::to_string(*o.max_speed_last_lap) + " m/s (or no lap)");
    }
    if (o.min_speed_last_lap && !(v >= *o.min_speed_last_lap)) {
      failed.push_back("last lap's top speed " + std::to_string(v) + " m/s < " +
                       std::to_string(*o.min_speed_last_lap) + " m/s (or no lap)");
    }
  }
  if (o.expect_laps && static_cast<int>(laps.size()) < *o.expect_laps) {
    failed.push_back("laps: " + std::to_string(laps.size()) + " < " +
                     std::to_string(*o.expect_laps) + " (" + status + ")");
  }
  if (o.max_excess_m && std::max(0.0, max_excess) > *o.max_excess_m) {
    failed.push_back("excess " + std::to_string(max_excess) + " m > " +
                     std::to_string(*o.max_excess_m) + " m");
  }
  if (o.max_gap_pct && (worst_gap < -1e8 || worst_gap > *o.max_gap_pct)) {
    failed.push_back("flying-lap gap " + std::to_string(worst_gap) + "% > " +
                     std::to_string(*o.max_gap_pct) + "%");
  }
  if (o.max_zigzag_rad && replies.steeringZigzag() > *o.max_zigzag_rad) {
    failed.push_back("steering zigzag " + std::to_string(replies.steeringZigzag()) + " rad > " +
                     std::to_string(*o.max_zigzag_rad) + " rad");
  }
  out["checks_failed"] = failed;
  std::cout << out.dump() << std::endl;
  for (const auto& f : failed) std::cerr << "outside_plant: FAIL: " << f << "\n";
  return failed.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "outside_plant: " << e.what() << "\n";
    return 2;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "outside_plant: " << e.what() << "\n";
    return 3;
  }
}
