#include "clients/cli/command_usage.hpp"

#include <algorithm>
#include <vector>

#include "clients/cli/job_option_flags.hpp"

namespace pitwall::cli {

namespace {

struct CommandText {
  const char* name;
  const char* synopsis;  // the lines `pitwall --help` lists for the command
  const char* details;   // what `pitwall CMD --help` adds below them
};

// One table for both the full and the per-command usage, so the two cannot disagree.
const std::vector<CommandText>& commandTexts() {
  static const std::vector<CommandText> texts = {
      {"track", "  pitwall track info TRACK\n",
       "Prints the track's facts as JSON: format, points, length_m, min/max width, max |kappa|.\n"},
      {"vehicle", "  pitwall vehicle default\n  pitwall vehicle check FILE\n",
       "default: the default car's JSON (edit it, pass it with --vehicle).\n"
       "check:   validates a vehicle file; a bad key is exit 3 naming it.\n"},
      {"lto",
       "  pitwall lto --track TRACK [--vehicle FILE] [--scheme hermite-simpson|euler] [--nodes N]\n"
       "              [--no-refine] [--vmax MPS] --out FILE [--format tum|csv|json] [--max-iter "
       "K]\n"
       "              [--progress] [--linear-solver block-chain|mumps] [--model car|paper]\n"
       "              [--sensitivities] [--energy-per-lap-kwh KWH]\n",
       "Solves the minimum-lap-time race line and writes it to --out (only when solved).\n"
       "  --scheme     hermite-simpson (default) or euler (the paper's)\n"
       "  --model      car (default: the vehicle file's aero, load transfer, Magic Formula\n"
       "               with E, wheel inertia, rate limits) or paper (the paper's bicycle model)\n"
       "  --nodes      the paper's N; 0 or omitted = the scheme's default grid\n"
       "  --no-refine  no grid refinement where the line asks for more grip than the model gives\n"
       "  --vmax       upper bound on v_x [m/s]\n"
       "  --energy-per-lap-kwh  the accumulator energy one lap may take [kWh]; the JSON gives\n"
       "               energy_per_lap_kwh (used) and seconds_per_kwh (d lap time / d budget)\n"
       "  --format     tum (traj_race_cl.csv, default), csv (every state), json (summary + nodes)\n"
       "  --max-iter   Ipopt iteration limit (default 1000)\n"
       "  --progress   one line per Ipopt iteration on stderr\n"
       "  --sensitivities  the lap-time value of each vehicle parameter as a table on stderr\n"
       "               (the JSON on stdout always has them: \"sensitivities\")\n"
       "  --linear-solver  Ipopt's KKT solver: block-chain (default, the LTO's structure) or\n"
       "               mumps (general sparse; the same line, about twice the time)\n"},
      {"sim",
       "  pitwall sim --track TRACK --raceline FILE [--vehicle FILE] [--plant full|model]\n"
       "              [--plant-vehicle FILE] [--reference raceline|centerline] [--horizon N]\n"
       "              [--no-terminal] [--delay-steps D] [--grip-scale G] [--qp-cap N]\n"
       "              [--track-margin M] [--laps K] [--start flying|rest] [--max-time S]\n"
       "              [--actuator targets|rates] [--no-wheel-inertia] [--no-steering-lag]\n"
       "              [--steering-weight-scale W] [--qp-kernel auto|generic|avx2] [--seed N]\n"
       "              [--model car|paper] [--braking-speed-factor F] [--[no-]grip-observer]\n"
       "              [--adapt] [--out LOG.csv] [--quiet]\n",
       "Runs MPC-Curv in closed loop on the simulator; exit 0 only when the laps completed.\n"
       "Progress on stderr (each lap, and every 5 simulated seconds; --quiet: none), then one\n"
       "line of result in words; the JSON summary is the last stdout line.\n"
       "  --plant          full (default: aero, load transfer, lags, noise) or model\n"
       "  --model          the controller's (and the model plant's) equations: car (the\n"
       "                   vehicle file's whole car, with the lags on full) or paper; default:\n"
       "                   the race line's (its '# model:' line), car for a line without one\n"
       "  --actuator       how the car takes the command: rates (default: its ECU integrates\n"
       "                   them) or targets (angle and torque set points, the angle reported)\n"
       "  --start          flying (on the race line at its speed, default) or rest (v = 0;\n"
       "                   the default with --adapt)\n"
       "  --plant-vehicle  simulate another car than the controller plans with\n"
       "  --horizon        MPC horizon in steps of 25 ms (default 40)\n"
       "  --no-terminal    drop the terminal speed bound\n"
       "  --delay-steps    delay compensation in control periods (2 on full, 0 on model)\n"
       "  --grip-scale     grip the controller believes the car has (1)\n"
       "  --grip-observer, --no-grip-observer  learn the grip from the measured accelerations\n"
       "                   and plan with it once clearly below --grip-scale's, or not (default:\n"
       "                   on with --model car, off with paper)\n"
       "  --qp-cap         QP iterations per step (24, 0 = no cap)\n"
       "  --qp-kernel      copy of the QP solver: auto (AVX2 where the CPU has it,\n"
       "                   or PITWALL_QP_KERNEL), generic or avx2\n"
       "  --track-margin   back-off from the edges [m] (default: the vehicle's edge_margin_m,\n"
       "                   the corridor the LTO plans in; a warning when the line's differs)\n"
       "  --braking-speed-factor  where the line's speed falls ahead, every stage of the plan\n"
       "                   stays below F times it, or what braking from the measured speed\n"
       "                   at 0.8 of the car's grip reaches where that is higher (0.98 with\n"
       "                   --model car, 0 = off: the paper's default)\n"
       "  --no-wheel-inertia       plan without the wheels' inertia (with it on full)\n"
       "  --no-steering-lag        plan without the steering's lag (with it on full)\n"
       "  --steering-weight-scale  factor on the steering-rate weight (10 on full, 1 on model)\n"
       "  --seed           seed of the plant's estimation noise (1)\n"
       "  --adapt          lap 1 on the line as given (from rest unless --start flying, at 0.9\n"
       "                   of the believed grip), the car identified from its log (pitwall\n"
       "                   identify; another lap when the log does not determine it), its LTO\n"
       "                   re-solved and the next laps driven on the new line with the\n"
       "                   identified car (--laps default 3)\n"},
      {"identify",
       "  pitwall identify --log LOG.csv [--vehicle FILE] [--model car|paper]\n"
       "                   [--out-vehicle FILE] [--track TRACK --out RACELINE]\n",
       "Identifies the car a logged lap was driven with (the sim's log format, docs/sim.md):\n"
       "the grip D of each axle and the mass, by least squares on the model's accelerations,\n"
       "each with a 95% interval (a table on stderr, JSON on stdout). A log that does not\n"
       "determine them (too short, no corner near the limit) is exit 3 naming which.\n"
       "  --model        the equations of the fit: car (default, the vehicle file's whole car)\n"
       "                 or paper\n"
       "  --out-vehicle  the vehicle file with the identified values\n"
       "  --track/--out  also solve the identified car's race line on TRACK into RACELINE (TUM)\n"
       "On a pitwall-server, as a job the team can see: pitwall identify-job.\n"},
      {"submit",
       "  pitwall submit (--track FILE [--name N] | --track-id N) [--vehicle FILE | --vehicle-id "
       "N]\n"
       "                 [LTO OPTIONS] [--idempotency-key K] [--wait [--quiet]] [--timeout S]\n"
       "  pitwall submit --lto-job N [--vehicle-id N] [SIM OPTIONS] [--wait]\n",
       "Queues an LTO job (uploading the track or vehicle file first when given) or, with\n"
       "--lto-job, a sim job on that job's race line. --wait follows it to its end.\n"
       "Every job option is a flag (the API's option table, docs/api.md \"Job options\"; the\n"
       "server judges the values; none = null):\n"},
      {"status", "  pitwall status JOB\n",
       "Prints the job's state, progress and result summary.\n"},
      {"wait", "  pitwall wait JOB [--timeout S] [--quiet]\n",
       "Follows the job's event stream: a progress bar on a terminal, plain lines otherwise.\n"
       "exit 0 succeeded, 1 failed or cancelled, 6 timed out.\n"},
      {"fetch",
       "  pitwall fetch (JOB | --track-id N [--vehicle-id N]) [--format tum|csv|json] --out FILE\n",
       "Downloads a job's race line, or the one deployed for a track and car.\n"},
      {"jobs",
       "  pitwall jobs [--state S] [--type lto|sim|sweep|frontier|identify|sweep_part]\n"
       "               [--track-id N] [--vehicle-id N] [--limit N]\n",
       "Lists jobs, newest first (a table on stderr, JSON on stdout).\n"},
      {"sweep",
       "  pitwall sweep (--track FILE | --track-id N) [--vehicle FILE | --vehicle-id N]\n"
       "                --param KEY=FROM:TO:POINTS [--param KEY=FROM:TO:POINTS] [LTO OPTIONS]\n"
       "                [--csv FILE] [--timeout S] [--quiet]\n",
       "Queues a sweep job: the LTO at every point of one or two parameters' linspaces (KEY a\n"
       "vehicle field such as mass_kg or tire_front.D, or a numeric LTO option such as tolerance;\n"
       "options.vx_max_mps for the option that shares a vehicle field's name; at most 400\n"
       "points), each point warm-started from its neighbour, the points spread over the server's\n"
       "workers. Follows it to its end and prints the table (point, values, state, lap time, dT/d\n"
       "of each swept parameter); --csv FILE writes its CSV form.\n"
       "exit 0 succeeded, 1 failed or cancelled, 6 timed out.\n"},
      {"frontier",
       "  pitwall frontier (--track FILE | --track-id N) [--vehicle FILE | --vehicle-id N]\n"
       "                   --energy FROM:TO:POINTS [LTO OPTIONS] [--csv FILE] [--timeout S]\n"
       "                   [--quiet]\n",
       "Queues a frontier job: the lap-time-versus-energy frontier, the LTO at POINTS energy\n"
       "budgets per lap from FROM to TO [kWh] (rising, 2 to 51 points, FROM above the least any\n"
       "lap of the track can take), each warm-started from its neighbour along the budget. Prints\n"
       "the table (budget, state, lap time, energy the lap used, seconds per kWh: d lap time /\n"
       "d budget, 0 where the budget does not bind); --csv FILE writes its CSV form.\n"
       "exit 0 succeeded, 1 failed or cancelled, 6 timed out.\n"},
      {"identify-job",
       "  pitwall identify-job (--log LOG.csv [--log-name N] | --log-id N)\n"
       "                       (--track FILE [--name N] | --track-id N)\n"
       "                       [--vehicle FILE | --vehicle-id N] [--model car|paper]\n"
       "                       [--idempotency-key K] [--wait [--quiet] [--timeout S]\n"
       "                       [--out-vehicle FILE] [--out RACELINE [--format tum|csv|json]]]\n",
       "Queues an identify job, pitwall identify on the server (docs/identify.md). Uploads\n"
       "the log (the sim's log format; a stored one with --log-id) and the track or vehicle file\n"
       "when given, then queues the job for the car of --vehicle (default car). --wait follows it "
       "to\n"
       "its end and prints the identified grip D of each axle and the mass with their 95%\n"
       "intervals (a table on stderr, the JSON line on stdout). The server stores the identified\n"
       "car as a vehicle (identified_vehicle_id) and solves its race line: --out-vehicle writes\n"
       "that car's vehicle file, --out its race line (TUM by default).\n"
       "  --model   the equations of the fit and of the LTO: car (the server's default) or paper\n"
       "exit 0 queued (succeeded with --wait), 1 failed or cancelled, 3 refused (the server's\n"
       "problem detail is printed: a log it cannot read, a log off the track), 6 timed out.\n"},
      {"compare",
       "  pitwall compare JOB_A JOB_B [--sectors corners|K | --sector-starts S1,S2,...]\n"
       "                  [--lap-a N] [--lap-b N]\n",
       "Compares two laps of one track (GET /v1/compare), each a succeeded LTO job's race line or\n"
       "a lap of a finished sim job (--lap-a/--lap-b; default its fastest): both lap times, the\n"
       "delta (B - A), what differs between the jobs (options, vehicle, solver) and every "
       "sector's\n"
       "times and slowest speeds, as a table on stdout. Sectors: the corners found from the\n"
       "curvature (default), K equal-length ones, or ones starting at the given s [m].\n"},
      {"log", "  pitwall log JOB [--out FILE]\n",
       "Downloads a finished sim job's log (docs/sim.md: one row per 25 ms control period) to\n"
       "FILE, or writes the CSV on stdout without --out (then it is the only output). An LTO job\n"
       "has no log: its race line is `pitwall fetch`.\n"},
      {"analysis",
       "  pitwall analysis JOB [--lap N] [--sectors corners|K | --sector-starts S1,S2,...] "
       "[--json]\n",
       "The lap analysis of a finished sim job or a succeeded LTO job (GET "
       "/v1/jobs/{id}/analysis):\n"
       "every lap's time, gap to the plan, deadline misses and largest |n|, then the sectors of\n"
       "one lap (--lap, default the fastest complete one) against the plan, as tables on stdout;\n"
       "the last line the same as JSON. --json: the whole analysis (channels over s, g-g) only.\n"},
      {"regress",
       "  pitwall regress --suite SUITE.json (--local | --server URL) (--baseline FILE | "
       "--against-db)\n"
       "                  [--junit FILE] [--html FILE] [--data-dir DIR] [--write-baseline FILE]\n"
       "                  [--no-record]      exit 1 when a case regressed (docs/regress.md)\n",
       "Solves every case of the suite and compares lap and solve times with the baseline.\n"},
  };
  return texts;
}

bool isRemote(const std::string& name) {
  static const std::vector<std::string> remote = {"submit", "status",   "wait",        "fetch",
                                                  "jobs",   "compare",  "log",         "analysis",
                                                  "sweep",  "frontier", "identify-job"};
  return std::find(remote.begin(), remote.end(), name) != remote.end();
}

constexpr const char* kServerNote =
    "against a pitwall-server (--server URL or $PITWALL_SERVER, default http://127.0.0.1:8080;\n"
    "--token T or $PITWALL_TOKEN):\n";

constexpr const char* kCommonNotes =
    "TRACK: TUM/EPFL centre-line CSV, fssim cone YAML, FSDS/EUFS/EPFL cone CSV, MPCC or Pitwall "
    "JSON.\n"
    "The last stdout line of every command is one JSON object.\n"
    "exit codes: 0 ok, 1 not solved (lto) / not completed (sim) / job failed or cancelled, 2 "
    "usage,\n"
    "            3 bad track or vehicle input (or the server refused the request), 4 output not "
    "written,\n"
    "            5 server unreachable or server error, 6 wait timed out, 7 fetch --track-id: "
    "nothing\n"
    "            deployed (the newest succeeded race line was written)\n";

}  // namespace

std::string commandUsage(const std::string& command) {
  for (const CommandText& t : commandTexts()) {
    if (command != t.name) continue;
    std::string text = std::string("usage:\n") + t.synopsis + "\n" + t.details;
    if (command == "sweep" || command == "frontier") {
      text += "LTO OPTIONS\n" + jobOptionFlagsUsage("lto");
    }
    if (command == "submit") {
      text += "LTO OPTIONS\n" + jobOptionFlagsUsage("lto") + "SIM OPTIONS\n" +
              jobOptionFlagsUsage("sim");
    }
    if (isRemote(command)) text += std::string("\n") + kServerNote;
    return text + "\n" + kCommonNotes;
  }
  return "";
}

std::string fullUsage() {
  std::string local = "usage:\n";
  std::string remote = std::string("\n") + kServerNote;
  for (const CommandText& t : commandTexts()) (isRemote(t.name) ? remote : local) += t.synopsis;
  return local + remote +
         "  pitwall --version                             the solver version race lines carry\n"
         "  pitwall CMD --help                            one command's options\n\n" +
         kCommonNotes;
}

bool asksForHelp(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(),
                     [](const std::string& a) { return a == "--help" || a == "-h"; });
}

}  // namespace pitwall::cli
