// mpc-curv: the real-time MPC-Curv program for the car (docs/car.md). Reads state estimates as
// NDJSON on stdin (or a recorded log with --replay), answers each with one command line on
// stdout, and ends with deadline statistics on stderr. Everything but the wiring lives in the
// small testable units next to this file.
#include <fcntl.h>
#include <unistd.h>
#include <cmath>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/car/car_loop.hpp"
#include "clients/car/car_options.hpp"
#include "clients/car/line_command.hpp"
#include "clients/car/line_loader.hpp"
#include "clients/car/line_reader.hpp"
#include "clients/car/race_line_controller.hpp"
#include "clients/car/realtime.hpp"
#include "clients/car/signal_flags.hpp"
#include "clients/car/state_csv.hpp"
#include "clients/car/state_message.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/sim/actuator_input.hpp"
#include "solver/sim/sim_report.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/model_kind.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace {

using namespace pitwall;
using namespace pitwall::car;

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitUsage = 2;
constexpr int kExitBadInput = 3;
constexpr int kExitOutputClosed = 4;

struct Setup {
  VehicleParams vehicle;
  std::optional<Track> track;
  RaceLine line;
};

Setup load(const CarOptions& o) {
  Setup s;
  s.vehicle = o.vehicle.empty() ? defaultVehicle() : loadVehicleFile(o.vehicle);
  s.track.emplace(Track::fromSource(loadTrackFile(o.track)));
  s.line = loadRaceLineFile(o.raceline);
  return s;
}

bool writeText(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size()) return false;
  return std::fputc('\n', stdout) != EOF && std::fflush(stdout) == 0;
}

// The reply line to a finished race line request, installing the line when it was read; the old
// line stays in use otherwise.
std::string answerLineRequest(RaceLineController& controller, FinishedLoad done) {
  const LineRequest& request = done.request;
  const LineRequestOrigin& origin = request.origin;
  nlohmann::ordered_json reply;
  const std::string& error = done.error;
  LineLoad loaded;
  if (error.empty()) loaded = controller.install(std::move(done.line));
  reply["type"] = error.empty() ? "line_loaded" : "line_rejected";
  if (origin.signal) {
    reply["signal"] = "SIGHUP";
    reply["after_seq"] = origin.seq;
  } else {
    reply["seq"] = origin.seq;
  }
  reply["ok"] = error.empty();
  reply["path"] = request.path;
  char at[64];
  std::snprintf(at, sizeof at, origin.signal ? "SIGHUP after seq %lld" : "seq %lld", origin.seq);
  if (error.empty()) {
    reply["points"] = loaded.points;
    reply["length_m"] = loaded.length_m;
    reply["lap_time_s"] = loaded.lap_time_s;
    reply["load_ms"] = loaded.load_ms;
    reply["install_ms"] = loaded.install_ms;
    for (const std::string& w : loaded.warnings) {
      std::fprintf(stderr, "mpc-curv: %s: warning: %s\n", at, w.c_str());
    }
    std::fprintf(stderr,
                 "mpc-curv: %s: race line '%s' loaded (%zu points, %.1f ms beside the loop)\n", at,
                 request.path.c_str(), loaded.points, loaded.load_ms);
  } else {
    reply["error"] = error;
    std::fprintf(stderr, "mpc-curv: %s: race line '%s' not loaded, the old one stays: %s\n", at,
                 request.path.c_str(), error.c_str());
  }
  return reply.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

bool writeCommand(const Command& command) {
  char buf[kCommandBufferBytes];
  const std::size_t n = formatCommand(command, buf, sizeof buf);
  if (n == 0) return false;
  if (std::fwrite(buf, 1, n, stdout) != n) return false;
  return std::fflush(stdout) == 0;
}

int run(const CarOptions& options) {
  Setup setup;
  try {
    setup = load(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpc-curv: %s\n", e.what());
    return kExitBadInput;
  }

  UniqueFd replay;
  if (!options.replay.empty()) {
    replay = UniqueFd(::open(options.replay.c_str(), O_RDONLY | O_CLOEXEC));
    if (!replay) {
      std::fprintf(stderr, "mpc-curv: cannot open replay log '%s': %s\n", options.replay.c_str(),
                   std::strerror(errno));
      return kExitBadInput;
    }
  }

  MpcOptions mpc_options = options.settings == "car" ? withCarSettings(MpcOptions{}) : MpcOptions{};
  mpc_options.horizon = options.horizon;
  mpc_options.terminal_speed_constraint = options.terminal;
  mpc_options.actuator = *parseActuatorInput(options.actuator);
  mpc_options.model = *parseModelKind(options.model);
  mpc_options.grip_scale = options.grip_scale;
  if (!options.grip_observer.empty()) mpc_options.grip_observer = options.grip_observer == "on";
  std::unique_ptr<RaceLineController> controller;
  try {
    controller = std::make_unique<RaceLineController>(
        setup.vehicle, *setup.track, mpc_options, options.reference == "centerline", setup.line);
  } catch (const RaceLineError& e) {
    std::fprintf(stderr, "mpc-curv: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // A setting the controller refuses, e.g. PITWALL_QP_KERNEL naming no kernel it has.
    std::fprintf(stderr, "mpc-curv: %s\n", e.what());
    return kExitUsage;
  }
  CarLoop loop(setup.vehicle, *controller, LoopSettings{mpc_options.dt, options.stale_ms / 1000.0});

  // One corridor for both levels: a line planned for another car or margin is worth a warning.
  for (const std::string& mismatch : controller->mismatches()) {
    std::fprintf(stderr, "mpc-curv: warning: %s\n", mismatch.c_str());
  }
  // The first plans are built now, for the places a car starts from, so that no reply (the first
  // included) waits for a cold start; a first state far from all of them starts cold within the
  // step's cap.
  const auto prepare_start = std::chrono::steady_clock::now();
  controller->prepareFirstStates();
  const double prepare_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prepare_start)
          .count();

  // New race lines are read beside the loop; a finished one is taken into use between two
  // periods, and its reply written then. The wait for input also ends when one is ready. Started
  // before the real-time request: its thread keeps the normal scheduler and any CPU (both are
  // per thread), mlockall then locks its small stack with the rest (a RLIMIT_MEMLOCK too tight
  // for that is refused there), and a thread that cannot be made stops the binary before its
  // ready line.
  std::optional<LineLoader> loader;
  try {
    loader.emplace(
        [&line_source = *controller](const std::string& path) { return line_source.read(path); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpc-curv: %s\n", e.what());
    return kExitInternal;
  }

  // After start-up (the files read, the plans prepared), before the first state: the loop runs
  // on the real-time scheduler and touches no page that is not resident.
  RealtimeState realtime;
  try {
    realtime = enterRealtime({options.realtime_priority, options.cpu});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpc-curv: %s\n", e.what());
    return kExitBadInput;
  }

  {
    nlohmann::ordered_json ready;
    ready["event"] = "ready";
    ready["reference"] = options.reference;
    ready["reference_length_m"] = controller->reference().length();
    ready["horizon"] = mpc_options.horizon;
    ready["dt_s"] = mpc_options.dt;
    ready["terminal_speed_constraint"] = mpc_options.terminal_speed_constraint;
    ready["settings"] = options.settings;
    ready["model"] = options.model;
    ready["grip_scale"] = mpc_options.grip_scale;
    ready["grip_observer"] = gripObserverOf(mpc_options);
    ready["delay_steps"] = mpc_options.delay_steps;
    ready["track_margin_m"] = controller->mpc().trackMargin();
    ready["actuator"] = options.actuator;
    ready["prepared"] = nlohmann::ordered_json::array({"at rest on the race line's start",
                                                       "at rest on the centre line there",
                                                       "flying on the race line's start"});
    ready["prepared_plans"] = controller->mpc().preparedPlans();
    ready["prepare_ms"] = prepare_ms;
    ready["qp_kernel"] = qpKernelName(controller->mpc().qpKernel());
    ready["stale_ms"] = options.stale_ms;
    nlohmann::ordered_json scheduler;
    scheduler["policy"] = realtime.policy;
    scheduler["priority"] = realtime.priority;
    scheduler["memory_locked"] = realtime.memory_locked;
    scheduler["cpu"] =
        realtime.cpu < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(realtime.cpu);
    ready["scheduler"] = scheduler;
    ready["input"] = options.replay.empty() ? "stdin" : options.replay;
    std::fprintf(stderr, "%s\n", ready.dump().c_str());
  }

  const int wake_fd = loader->wakeFd();
  // The grip the controller plans with, as last said on stderr.
  double announced_grip = controller->mpc().plannedGripScale();
  LineReader reader(replay ? replay.get() : STDIN_FILENO, kMaxStateLineBytes,
                    [wake_fd](int fd) { return waitForInputOrWake(fd, wake_fd); });
  // A replay reads as fast as it can: its loads are waited for, so a replay is deterministic.
  const bool wait_for_loads = static_cast<bool>(replay);
  bool output_closed = false;
  // Every write to stdout that fails ends the loop the same way: said once, then exit 4.
  const auto closeOutput = [&output_closed] {
    std::fprintf(stderr, "mpc-curv: cannot write to stdout: %s\n", std::strerror(errno));
    output_closed = true;
  };
  const auto answerFinished = [&](FinishedLoad done) {
    return writeText(answerLineRequest(*controller, std::move(done)));
  };
  // SIGHUP reads the race line again from here: the start's file, or the last one load_line named.
  std::string reload_path = options.raceline;
  std::optional<StateCsv> csv;
  bool first = true;
  std::string_view line;
  StateMessage message;
  while (stopSignal() == 0) {
    // Between two periods: a line read meanwhile is taken into use, and the next state is
    // answered on it.
    bool written = true;
    while (written) {
      std::optional<FinishedLoad> done = loader->take();
      if (!done) break;
      written = answerFinished(std::move(*done));
    }
    if (written && takeReloadRequest()) {
      loader->request({reload_path, {loop.seq(), true}, ""});
      if (wait_for_loads) written = answerFinished(loader->wait());
    }
    if (!written) {
      closeOutput();
      break;
    }
    const LineReader::Result result = reader.next(line);
    if (result == LineReader::Result::Interrupted) continue;  // a signal: look at the flags
    if (result == LineReader::Result::End) break;
    if (first && replay && result == LineReader::Result::Line) {
      first = false;
      csv = StateCsv::fromHeader(line);
      if (csv) {
        if (!csv->missingColumns().empty()) {
          std::string missing;
          for (const auto& c : csv->missingColumns()) missing += (missing.empty() ? "" : ", ") + c;
          std::fprintf(stderr, "mpc-curv: replay log '%s' lacks the columns %s\n",
                       options.replay.c_str(), missing.c_str());
          return kExitBadInput;
        }
        if (csv->derivesPsi()) {
          // The simulator logs s and mu on the track's centre line.
          const Track& centre = *setup.track;
          csv->setHeadingAt([&centre](double s) { return centre.heading(s); });
          std::fprintf(stderr,
                       "mpc-curv: the log has no psi: psi = heading(s) + mu on the track's "
                       "centre line\n");
        }
        continue;  // the header gets no command
      }
    }
    first = false;
    if (!csv && result == LineReader::Result::Line) {
      if (const auto request = parseLineCommand(line)) {
        if (request->ok()) reload_path = request->path;
        // Queued even when refused, so that the replies keep the order of the requests.
        loader->request({request->path, {loop.countOtherLine(), false}, request->error});
        if (wait_for_loads && !answerFinished(loader->wait())) {
          closeOutput();
          break;
        }
        continue;
      }
    }
    if (result == LineReader::Result::TooLong) {
      message = StateMessage{};
      message.error = "line longer than " + std::to_string(kMaxStateLineBytes) + " bytes";
    } else {
      message = csv ? csv->parse(line) : parseStateMessage(line);
    }
    const Command& command = loop.step(message);
    if (!writeCommand(command)) {
      closeOutput();
      break;
    }
    if (!loop.lastNotice().empty()) {
      std::fprintf(stderr, "mpc-curv: seq %lld: %s%s\n", command.seq, loop.lastNotice().c_str(),
                   command.mode == CommandMode::Stop ? " -> stop" : "");
    }
    if (std::fabs(controller->mpc().plannedGripScale() - announced_grip) >= 0.01) {
      announced_grip = controller->mpc().plannedGripScale();
      std::fprintf(stderr, "mpc-curv: seq %lld: planning with %.3f of the vehicle file's grip%s\n",
                   command.seq, announced_grip,
                   controller->mpc().gripObserver() ? " (grip observer)" : "");
    }
    if (options.stats_every > 0 && command.seq % options.stats_every == 0) {
      std::fprintf(stderr, "%s\n", loop.stats().toJson().c_str());
    }
  }
  // At the end of the input every request still gets its reply (not after a stop signal).
  while (!output_closed && stopSignal() == 0 && loader->pending()) {
    if (!answerFinished(loader->wait())) closeOutput();
  }
  const int stopped_by = stopSignal();
  if (stopped_by != 0) std::fprintf(stderr, "mpc-curv: signal %d, stopping\n", stopped_by);
  if (const auto learnt = learntGripOf(controller->mpc())) {
    nlohmann::ordered_json grip;
    grip["event"] = "grip";
    const nlohmann::json fields = learntGripJson(*learnt);
    for (const auto& field : fields.items()) grip[field.key()] = field.value();
    std::fprintf(stderr, "%s\n", grip.dump().c_str());
  }
  std::fprintf(stderr, "%s\n", loop.stats().toJson().c_str());
  if (output_closed) return kExitOutputClosed;
  return stopped_by != 0 ? 128 + stopped_by : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  installSignalHandlers();
  CarOptions options;
  try {
    options = parseCarOptions(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "mpc-curv: %s\n\n%s", e.what(), kCarUsage);
    return kExitUsage;
  }
  if (options.help) {
    std::fputs(kCarUsage, stdout);
    return kExitOk;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpc-curv: internal error: %s\n", e.what());
    return kExitInternal;
  }
}
