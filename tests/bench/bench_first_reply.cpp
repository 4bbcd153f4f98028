// The car binary's first reply from different first states: MpcCurv prepared as mpc-curv prepares
// it (clients/car/first_states.hpp, car settings), then one control() for the first state. Per
// state: how the plan began (prepared or cold), whether it solved, its QP iterations, the
// solve time (median and max of --repeats fresh controllers), and how far its first command and
// plan are from the controller's converged answer for that state (a plan prepared for exactly
// that state, uncapped, then the same first step): the steering and throttle rates, and the
// largest difference of n and v_x over the plan. Prints one JSON line per state.
//   build/bin/bench_first_reply --track FSG.yaml --race-line fsg_race.csv [--repeats 5]
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/car/first_states.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/simulator.hpp"
#include "solver/sim/solve_time_stats.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace {

using namespace pitwall;

constexpr int kDriveSteps = 80;

struct Start {
  std::string name;
  CarState state;
};

CarState moved(CarState car, const Track& track, double ds, double n, double dpsi) {
  const double s = track.project({car.x, car.y}).s + ds;
  const Eigen::Vector2d p = track.toCartesian(s, n);
  car.x = p.x();
  car.y = p.y();
  car.psi = track.heading(s) + dpsi;
  return car;
}

std::vector<Start> starts(const RaceLine& line, const Track& track, const VehicleParams& v) {
  CarState rest;
  rest.x = line.x[0];
  rest.y = line.y[0];
  rest.psi = line.psi[0];
  const CarState flying = flyingStart(line, v);
  const double n_line = track.project({rest.x, rest.y}).n;
  const double s0 = track.project({rest.x, rest.y}).s;
  // The car's centre can be this far from the centre line inside the corridor.
  const double left = track.widthLeft(s0) - v.edge_margin - 0.5 * v.car_width;
  const double right = track.widthRight(s0) - v.edge_margin - 0.5 * v.car_width;
  CarState slow = flying;
  slow.vx = 0.5 * flying.vx;
  slow.r = 0.5 * flying.r;
  const double far = 0.3 * track.length();
  return {
      {"rest on the line", rest},
      {"rest on the centre line", moved(rest, track, 0.0, 0.0, 0.0)},
      {"rest at the left edge", moved(rest, track, 0.0, left, 0.0)},
      {"rest at the right edge", moved(rest, track, 0.0, -right, 0.0)},
      {"rest on the line, 0.2 rad off", moved(rest, track, 0.0, n_line, 0.2)},
      {"rest 3 m behind the line's start", moved(rest, track, -3.0, n_line, 0.0)},
      {"rest 10 m behind the line's start", moved(rest, track, -10.0, n_line, 0.0)},
      {"flying on the line", flying},
      {"flying on the centre line", moved(flying, track, 0.0, 0.0, 0.0)},
      {"flying at the left edge", moved(flying, track, 0.0, left, 0.0)},
      {"flying at half the line's speed", slow},
      {"flying, 0.1 rad off", moved(flying, track, 0.0, n_line, 0.1)},
      {"rest 30% down the track", moved(rest, track, far, 0.0, 0.0)},
      {"flying 30% down the track", moved(flying, track, far, 0.0, 0.0)},
  };
}

const char* startName(MpcCurv::PlanStart start) {
  switch (start) {
    case MpcCurv::PlanStart::Continued:
      return "continued";
    case MpcCurv::PlanStart::Prepared:
      return "prepared";
    case MpcCurv::PlanStart::Cold:
      return "cold";
    case MpcCurv::PlanStart::Recovered:
      return "recovered";
  }
  return "?";
}

// The controller's first 2 s from `start` on the model plant (noise-free), its first command
// already given: the states at each step.
std::vector<PlantState> drive(MpcCurv& mpc, const Track& track, const VehicleParams& v,
                              const CarState& start, const ControlOutput& first) {
  std::vector<PlantState> states;
  PlantState ps = plantFromCarState(track, start);
  Input u = first.u;
  const double dt = mpc.options().dt;
  for (int step = 1; step <= kDriveSteps; ++step) {
    ps = stepPlant(track, v, ps, u, dt, 10);
    states.push_back(ps);
    u = mpc.control(carStateFromPlant(track, ps, step * dt)).u;
  }
  return states;
}

int run(int argc, char** argv) {
  std::string track_path, line_path;
  int repeats = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--track") {
      track_path = argv[i + 1];
    } else if (a == "--race-line") {
      line_path = argv[i + 1];
    } else if (a == "--repeats") {
      repeats = std::max(1, std::atoi(argv[i + 1]));
    } else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  if (track_path.empty() || line_path.empty()) {
    std::cerr << "usage: bench_first_reply --track TRACK --race-line LINE [--repeats N]\n";
    return 2;
  }
  const Track track = Track::fromSource(loadTrackFile(track_path));
  const RaceLine line = loadRaceLineFile(line_path);
  const VehicleParams vehicle = defaultVehicle();
  const ReferencePath reference = ReferencePath::fromRaceLine(line, track);
  const MpcOptions options = withCarSettings(MpcOptions{});
  const std::vector<CarState> expected = car::expectedFirstStates(line, track, vehicle);
  for (const Start& start : starts(line, track, vehicle)) {
    // The converged answer: a plan prepared for exactly this state.
    MpcCurv exact(vehicle, reference, options);
    exact.prepare(start.state);
    const ControlOutput truth = exact.control(start.state);
    const std::vector<State> truth_plan = exact.predictedStates();
    const std::vector<PlantState> truth_run = drive(exact, track, vehicle, start.state, truth);

    std::vector<double> times;
    ControlOutput out;
    MpcCurv::PlanStart how = MpcCurv::PlanStart::Cold;
    std::vector<State> plan;
    double run_dn = 0.0, run_dvx = 0.0, run_ds = 0.0;
    for (int r = 0; r < repeats; ++r) {
      MpcCurv mpc(vehicle, reference, options);
      mpc.prepare(expected);
      out = mpc.control(start.state);
      times.push_back(out.solve_time_s * 1e3);
      how = mpc.lastPlanStart();
      plan = mpc.predictedStates();
      if (r + 1 == repeats) {
        const std::vector<PlantState> run = drive(mpc, track, vehicle, start.state, out);
        for (std::size_t k = 0; k < run.size(); ++k) {
          run_dn = std::max(run_dn, std::abs(run[k].x.n - truth_run[k].x.n));
          run_dvx = std::max(run_dvx, std::abs(run[k].x.vx - truth_run[k].x.vx));
        }
        run_ds = run.back().s - truth_run.back().s;
      }
    }
    double dn = 0.0, dvx = 0.0;
    for (std::size_t k = 0; k < plan.size(); ++k) {
      dn = std::max(dn, std::abs(plan[k].n - truth_plan[k].n));
      dvx = std::max(dvx, std::abs(plan[k].vx - truth_plan[k].vx));
    }
    // The baseline: the same state without a prepared plan (a cold start).
    double cold_dn = 0.0, cold_dvx = 0.0, cold_ds = 0.0;
    {
      MpcCurv cold(vehicle, reference, options);
      const ControlOutput first = cold.control(start.state);
      const std::vector<PlantState> run = drive(cold, track, vehicle, start.state, first);
      for (std::size_t k = 0; k < run.size(); ++k) {
        cold_dn = std::max(cold_dn, std::abs(run[k].x.n - truth_run[k].x.n));
        cold_dvx = std::max(cold_dvx, std::abs(run[k].x.vx - truth_run[k].x.vx));
      }
      cold_ds = run.back().s - truth_run.back().s;
    }
    const SolveTimeStats stats = summarizeSolveTimes(times);
    nlohmann::ordered_json row;
    row["start"] = start.name;
    row["plan"] = startName(how);
    row["ok"] = out.ok;
    row["qp_iterations"] = out.iterations;
    row["solve_ms"] = {{"median", stats.median_ms}, {"max", stats.max_ms}};
    row["steer_rate"] = out.u.steer_rate;
    row["steer_rate_converged"] = truth.u.steer_rate;
    row["throttle_rate"] = out.u.throttle_rate;
    row["throttle_rate_converged"] = truth.u.throttle_rate;
    row["plan_max_dn_m"] = dn;
    row["plan_max_dvx_mps"] = dvx;
    row["n_m"] = reference.path().project({start.state.x, start.state.y}).n;
    row["run_max_dn_m"] = run_dn;
    row["run_max_dvx_mps"] = run_dvx;
    row["converged_run_progress_m"] = truth_run.back().s - truth_run.front().s;
    row["run_ds_m"] = run_ds;
    row["cold_run_ds_m"] = cold_ds;
    row["cold_run_max_dn_m"] = cold_dn;
    row["cold_run_max_dvx_mps"] = cold_dvx;
    std::cout << row.dump() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_first_reply: " << e.what() << "\n";
    return 1;
  }
}
