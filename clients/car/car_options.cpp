#include "clients/car/car_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace pitwall::car {

const char* const kCarUsage = R"(usage:
  mpc-curv --track TRACK --raceline FILE [--vehicle FILE] [--reference raceline|centerline]
           [--horizon N] [--no-terminal] [--settings car|paper] [--actuator targets|rates]
           [--model car|paper] [--grip-scale G] [--[no-]grip-observer] [--stale-ms MS]
           [--replay LOG] [--stats-every K] [--realtime PRIORITY] [--cpu N]

Reads one JSON state estimate per line on stdin (or from LOG with --replay, as fast as possible)
and writes one JSON command per line on stdout; deadline statistics go to stderr as the last line.
--settings car (default) plans for a car that is not the model: delay compensation, 10 cm
margin, the wheels' inertia and the steering lag from the vehicle file, 10x steering-rate weight
(validated on the simulator's full plant); paper is the paper's controller.
--actuator targets (default): the car's actuators take delta_cmd and T_cmd as set points and it
reports the measured steering angle as delta; rates: its ECU integrates steer_rate and
throttle_rate. Every command carries both.
--model car (default): the controller predicts with the vehicle file's whole car (aero, load
transfer, the Magic Formula with E, wheel inertia, and with --settings car the steering and motor
lags); paper: with the paper's bicycle model, docs/vehicle.md "Models". The race line should be
planned with the same model (pitwall lto --model); a line that says another gets a warning.
--grip-scale G (default 1): the grip the controller believes the car has, relative to its vehicle
file (a wet or cold track); it plans with G times each tyre's D and sqrt(G) times the line's speed.
--grip-observer, --no-grip-observer (default: on with --model car, off with paper): learn the
grip from the measured lateral and yaw accelerations and plan with it once it is clearly below
G's; the ready line names it, each change is a line on stderr and a grip line ends the run
(docs/car.md "The grip observer").
A line {"type":"load_line","path":FILE} on stdin, or SIGHUP (the --raceline file, or the last
one load_line named, read again), loads a new race line between two periods.
--realtime PRIORITY: run under SCHED_FIFO at PRIORITY (1-99) with every page locked in memory
(needs root or CAP_SYS_NICE and CAP_IPC_LOCK; refused is exit 3 naming why); --cpu N: only on
core N. Both are taken after start-up, before the first state is read.
See docs/car.md for the protocol.
exit codes: 0 stream ended, 2 usage, 3 bad track/race line/vehicle/replay file or a refused
            --realtime/--cpu, 4 stdout closed, 1 internal error
)";

namespace {

long long parseInteger(const std::string& option, const std::string& text, long long min,
                       long long max) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < min || v > max) {
    throw UsageError(option + " needs an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  }
  return v;
}

double parsePositive(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v) || !(v > 0.0)) {
    throw UsageError(option + " needs a positive number, got '" + text + "'");
  }
  return v;
}

}  // namespace

CarOptions parseCarOptions(const std::vector<std::string>& args) {
  CarOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "--track") {
      o.track = value();
    } else if (a == "--raceline") {
      o.raceline = value();
    } else if (a == "--vehicle") {
      o.vehicle = value();
    } else if (a == "--reference") {
      o.reference = value();
      if (o.reference != "raceline" && o.reference != "centerline") {
        throw UsageError("--reference must be raceline or centerline, got '" + o.reference + "'");
      }
    } else if (a == "--horizon") {
      o.horizon = static_cast<int>(parseInteger(a, value(), 1, 1000));
    } else if (a == "--no-terminal") {
      o.terminal = false;
    } else if (a == "--settings") {
      o.settings = value();
      if (o.settings != "car" && o.settings != "paper") {
        throw UsageError("--settings must be car or paper, got '" + o.settings + "'");
      }
    } else if (a == "--actuator") {
      o.actuator = value();
      if (o.actuator != "targets" && o.actuator != "rates") {
        throw UsageError("--actuator must be targets or rates, got '" + o.actuator + "'");
      }
    } else if (a == "--model") {
      o.model = value();
      if (o.model != "paper" && o.model != "car") {
        throw UsageError("--model must be paper or car, got '" + o.model + "'");
      }
    } else if (a == "--grip-scale") {
      o.grip_scale = parsePositive(a, value());
      if (o.grip_scale > 1.5) throw UsageError("--grip-scale must be in (0, 1.5]");
    } else if (a == "--grip-observer" || a == "--no-grip-observer") {
      const std::string setting = a == "--grip-observer" ? "on" : "off";
      if (!o.grip_observer.empty() && o.grip_observer != setting) {
        throw UsageError("--grip-observer and --no-grip-observer exclude each other");
      }
      o.grip_observer = setting;
    } else if (a == "--stale-ms") {
      o.stale_ms = parsePositive(a, value());
    } else if (a == "--replay") {
      o.replay = value();
    } else if (a == "--stats-every") {
      o.stats_every = parseInteger(a, value(), 0, 1000000000);
    } else if (a == "--realtime") {
      o.realtime_priority = static_cast<int>(parseInteger(a, value(), 1, 99));
    } else if (a == "--cpu") {
      o.cpu = static_cast<int>(parseInteger(a, value(), 0, 1023));
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (o.help) return o;
  if (o.track.empty()) throw UsageError("--track is required");
  if (o.raceline.empty()) throw UsageError("--raceline is required");
  return o;
}

}  // namespace pitwall::car
