// The LTO's power limit and energy budget (docs/lto.md "Power and energy") against what the code
// did not produce: the closed form of constant-power acceleration integrated here by RK4, finite
// differences of re-solves at nearby budgets and powers, and the order of lap times in the budget.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/raceline/fsg_race_line.hpp"
#include "tests/unit/track/synthetic_tracks.hpp"

namespace pitwall {
namespace {

constexpr double kStraight = 200.0;

// Two 200 m straights between half circles of 20 m; 2.5 m to each edge keeps the line on the
// straight almost parallel to it (mu ~ 0), so its progress rate is its speed.
const Track& stadiumTrack() {
  static const Track track = Track::fromCenterline(test::stadium(kStraight, 20.0, 1.0, 2.5));
  return track;
}

// A car whose 20 kW bind from the corner exit on: 0.85 * 20 kW over the friction-limited motor
// force (2386 N) is 7.1 m/s.
VehicleParams lowPowerCar() {
  VehicleParams v = defaultVehicle();
  v.max_power_kw = 20.0;
  v.vx_max = 40.0;
  return v;
}

// dv/ds of the paper's model on a straight at full power: m v dv/dt = eta P / v * v - (C_r0 +
// C_r2 v^2) v, with dt = ds / v.
double constantPowerSlope(const VehicleParams& p, double v) {
  const double drive = p.drivetrain_efficiency * p.max_power_kw * kWattsPerKilowatt / v;
  return (drive - p.rolling_resistance - p.drag_coefficient * v * v) / (p.mass * v);
}

double rk4Speed(const VehicleParams& p, double v0, double distance) {
  const int steps = std::max(1, static_cast<int>(std::ceil(distance / 0.01)));
  const double h = distance / steps;
  double v = v0;
  for (int i = 0; i < steps; ++i) {
    const double k1 = constantPowerSlope(p, v);
    const double k2 = constantPowerSlope(p, v + 0.5 * h * k1);
    const double k3 = constantPowerSlope(p, v + 0.5 * h * k2);
    const double k4 = constantPowerSlope(p, v + h * k3);
    v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return v;
}

TEST(LtoPower, OnAStraightTheSpeedFollowsTheClosedFormOfConstantPower) {
  const VehicleParams car = lowPowerCar();
  LtoOptions options;
  options.sensitivities = false;
  const LtoResult r = solveLto(stadiumTrack(), car, options);
  ASSERT_TRUE(r.solved()) << r.message;
  const double cap = car.drivetrain_efficiency * car.max_power_kw * kWattsPerKilowatt;
  // The exported rows of the first straight where the motor gives all the power it may, from
  // 15 m on: before, the line still turns out of the corner (mu = -0.19 rad at s = 0).
  std::vector<const RaceLinePoint*> run;
  for (const RaceLinePoint& pt : r.points) {
    if (pt.s < 15.0 || pt.s > kStraight - 5.0) continue;
    const double power = car.motor_force * pt.T * pt.vx;
    if (power > 0.999 * cap) {
      run.push_back(&pt);
    } else if (!run.empty()) {
      break;  // the braking zone before the corner
    }
  }
  ASSERT_GE(run.size(), 40u) << "the power limit should bind over tens of metres";
  ASSERT_LE(r.max_accumulator_power_kw, car.max_power_kw * (1.0 + 1e-5));
  const RaceLinePoint& first = *run.front();
  double worst = 0.0;
  for (const RaceLinePoint* pt : run) {
    const double v = rk4Speed(car, first.vx, pt->s - first.s);
    worst = std::max(worst, std::abs(pt->vx - v) / v);
  }
  const double distance = run.back()->s - first.s;
  EXPECT_GT(run.back()->vx - first.vx, 3.0) << "accelerates over " << distance << " m";
  // 7.5e-4 when this was written, over 171 m from 20.3 to 25.5 m/s.
  EXPECT_LT(worst, 1.5e-3) << "over " << distance << " m from " << first.vx << " to "
                           << run.back()->vx << " m/s";
  RecordProperty("max_relative_speed_residual", std::to_string(worst));
}

// FSG on its default grid with the default car, and a binding budget of 80% of the energy that
// lap takes, re-solved on the same grid: the points the budget checks start from.
struct FsgBudget {
  LtoOptions options;
  LtoResult free_lap;
  LtoResult budget_lap;
  LtoSolutionPoint budget_point;
};

const FsgBudget& fsgBudget() {
  static const FsgBudget b = [] {
    FsgBudget out;
    // The default grid: on 200 nodes the budget's line passed the corridor between its points.
    out.options.nodes = defaultLtoNodes(test::fsgTrack(), out.options.scheme);
    out.options.sensitivities = false;
    out.free_lap = solveLto(test::fsgTrack(), defaultVehicle(), out.options);
    out.options.energy_per_lap_kwh = 0.8 * out.free_lap.energy_per_lap_kwh;
    out.budget_lap =
        solveLto(test::fsgTrack(), defaultVehicle(), out.options, {}, &out.budget_point);
    out.options.tolerance = 1e-9;  // for the re-solves
    return out;
  }();
  return b;
}

LtoResult resolveAtBudget(const FsgBudget& b, double kwh, const LtoSolutionPoint& from) {
  LtoOptions o = b.options;
  o.energy_per_lap_kwh = kwh;
  return resolveLto(test::fsgTrack(), defaultVehicle(), o, from);
}

TEST(LtoPower, SecondsPerKwhFromTheMultiplierMatchFiniteDifferencesOnFsg) {
  const FsgBudget& b = fsgBudget();
  ASSERT_TRUE(b.free_lap.solved()) << b.free_lap.message;
  ASSERT_TRUE(b.budget_lap.solved()) << b.budget_lap.message;
  const double budget = *b.options.energy_per_lap_kwh;
  // The exact energy stays below the budget by the smoothing's share (powertrain.hpp).
  EXPECT_LE(b.budget_lap.energy_per_lap_kwh, budget);
  EXPECT_GT(b.budget_lap.energy_per_lap_kwh, 0.99 * budget);
  ASSERT_TRUE(b.budget_lap.seconds_per_kwh.has_value());
  const double reported = *b.budget_lap.seconds_per_kwh;
  EXPECT_LT(reported, 0.0) << "more energy, a shorter lap";
  const double step = 0.01 * budget;
  const LtoResult more = resolveAtBudget(b, budget + step, b.budget_point);
  const LtoResult less = resolveAtBudget(b, budget - step, b.budget_point);
  ASSERT_TRUE(more.solved()) << more.message;
  ASSERT_TRUE(less.solved()) << less.message;
  const double fd = (more.lap_time_s - less.lap_time_s) / (2.0 * step);
  EXPECT_NEAR(reported, fd, 0.02 * std::abs(fd))
      << "budget " << budget << " kWh, lap " << b.budget_lap.lap_time_s << " s";
  RecordProperty("seconds_per_kwh", std::to_string(reported));
  RecordProperty("finite_difference", std::to_string(fd));
}

// With the sensitivities on (the default) the budget's seconds per kWh are the lap time's: the
// adjoint carries the budget's row as the border of the block chain and takes the regulariser's
// share off the multiplier. Judged against the lap times of re-solves at +-1% of the budget, which
// the objective's -lambda misses by more; and so are the parameters' values at a budget: motor
// force, whose regulariser share is 4/5 of dJ*/dp on FSG.
TEST(LtoPower, WithTheAdjointTheBudgetsSecondsPerKwhAreTheLapTimes) {
  const FsgBudget& b = fsgBudget();
  ASSERT_TRUE(b.budget_lap.solved()) << b.budget_lap.message;
  LtoOptions o = b.options;
  o.tolerance = LtoOptions{}.tolerance;
  o.sensitivities = true;
  const LtoResult lap = solveLto(test::fsgTrack(), defaultVehicle(), o);
  ASSERT_TRUE(lap.solved()) << lap.message;
  ASSERT_TRUE(lap.sensitivities.computed);
  EXPECT_TRUE(lap.sensitivities.regularization_removed);
  ASSERT_TRUE(lap.seconds_per_kwh.has_value());
  ASSERT_TRUE(lap.sensitivities.lap_seconds_per_kwh.has_value());
  EXPECT_EQ(*lap.seconds_per_kwh, *lap.sensitivities.lap_seconds_per_kwh);
  EXPECT_EQ(ltoSummaryJson(lap).at("seconds_per_kwh_of"), "lap_time");
  ASSERT_TRUE(b.budget_lap.seconds_per_kwh.has_value());
  const double objective = *b.budget_lap.seconds_per_kwh;  // the fixture's: no adjoint
  EXPECT_EQ(ltoSummaryJson(b.budget_lap).at("seconds_per_kwh_of"), "objective");

  const double budget = *b.options.energy_per_lap_kwh;
  const double step = 0.01 * budget;
  const LtoResult more = resolveAtBudget(b, budget + step, b.budget_point);
  const LtoResult less = resolveAtBudget(b, budget - step, b.budget_point);
  ASSERT_TRUE(more.solved() && less.solved());
  const double fd = (more.lap_time_s - less.lap_time_s) / (2.0 * step);
  const double reported = *lap.seconds_per_kwh;
  std::printf("[ budget ] s/kWh: lap time's %.4f, objective's %.4f, re-solves +-1%% %.4f\n",
              reported, objective, fd);
  EXPECT_NEAR(reported, fd, 0.005 * std::abs(fd));
  EXPECT_LT(std::abs(reported - fd), std::abs(objective - fd));

  const ParameterSensitivity* motor = nullptr;
  for (const ParameterSensitivity& p : lap.sensitivities.parameters) {
    if (p.key == "motor_force_n") motor = &p;
  }
  ASSERT_NE(motor, nullptr);
  ASSERT_TRUE(motor->seconds_per_percent.has_value());
  double laps[2] = {0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    VehicleParams car = defaultVehicle();
    car.motor_force = motor->value * (side == 0 ? 1.01 : 0.99);
    LtoOptions check = b.options;
    check.tolerance = 1e-10;
    const LtoResult r = resolveLto(test::fsgTrack(), car, check, b.budget_point);
    ASSERT_TRUE(r.solved()) << r.message;
    laps[side] = r.lap_time_s;
  }
  const double motor_fd = (laps[0] - laps[1]) / 2.0;
  const double motor_objective = motor->objective_seconds_per_unit * motor->value / 100.0;
  std::printf(
      "[ budget ] motor force s per 1%%: lap time's %.4e, objective's %.4e, re-solves %.4e\n",
      *motor->seconds_per_percent, motor_objective, motor_fd);
  EXPECT_NEAR(*motor->seconds_per_percent, motor_fd, std::max(0.02 * std::abs(motor_fd), 1e-4));
}

TEST(LtoPower, ABudgetSolveReportsTheLinearSolverItUsed) {
  // On the stadium with a budget (10 kWh, far from binding): the block chain (the default)
  // takes the budget's row as its border, so no run falls back and the result names it; MUMPS
  // asked for is MUMPS used.
  LtoOptions options;
  options.refine = false;
  options.sensitivities = false;
  ASSERT_EQ(options.linear_solver, LtoLinearSolver::BlockChain);
  options.energy_per_lap_kwh = 10.0;
  const LtoResult chain_lap = solveLto(stadiumTrack(), defaultVehicle(), options);
  options.linear_solver = LtoLinearSolver::Mumps;
  const LtoResult mumps_lap = solveLto(stadiumTrack(), defaultVehicle(), options);
  ASSERT_TRUE(chain_lap.solved()) << chain_lap.message;
  ASSERT_TRUE(mumps_lap.solved()) << mumps_lap.message;
  EXPECT_EQ(chain_lap.linear_solver, LtoLinearSolver::BlockChain);
  EXPECT_EQ(chain_lap.linear_solver_fallbacks, 0);
  EXPECT_EQ(mumps_lap.linear_solver, LtoLinearSolver::Mumps);
  EXPECT_EQ(ltoSummaryJson(chain_lap).at("linear_solver"), "block-chain");
  EXPECT_EQ(ltoSummaryJson(mumps_lap).at("linear_solver"), "mumps");
  EXPECT_NEAR(chain_lap.lap_time_s, mumps_lap.lap_time_s, 1e-6 * mumps_lap.lap_time_s);
  RecordProperty("block_chain_iterations", std::to_string(chain_lap.iterations));
  RecordProperty("mumps_iterations", std::to_string(mumps_lap.iterations));
  RecordProperty("block_chain_solve_s", std::to_string(chain_lap.solve_time_s));
  RecordProperty("mumps_solve_s", std::to_string(mumps_lap.solve_time_s));
}

// The fixture's binding budget on FSG went through the bordered block chain; MUMPS, which shares
// no code with it, must find the same lap: the same time, energy and seconds per kWh, in about
// as many iterations (both factorise the same matrices).
TEST(LtoPower, ABudgetSolveWithTheBlockChainGivesMumpsLapOnFsg) {
  const FsgBudget& b = fsgBudget();
  ASSERT_TRUE(b.budget_lap.solved()) << b.budget_lap.message;
  EXPECT_EQ(b.budget_lap.linear_solver, LtoLinearSolver::BlockChain);
  EXPECT_EQ(b.budget_lap.linear_solver_fallbacks, 0);
  LtoOptions o = b.options;
  o.tolerance = LtoOptions{}.tolerance;  // as the fixture's budget lap was solved
  o.linear_solver = LtoLinearSolver::Mumps;
  const LtoResult mumps = solveLto(test::fsgTrack(), defaultVehicle(), o);
  ASSERT_TRUE(mumps.solved()) << mumps.message;
  EXPECT_EQ(mumps.linear_solver, LtoLinearSolver::Mumps);
  EXPECT_EQ(b.budget_lap.nodes, mumps.nodes);
  EXPECT_NEAR(b.budget_lap.lap_time_s, mumps.lap_time_s, 1e-6 * mumps.lap_time_s);
  EXPECT_NEAR(b.budget_lap.energy_per_lap_kwh, mumps.energy_per_lap_kwh,
              1e-6 * mumps.energy_per_lap_kwh);
  ASSERT_TRUE(b.budget_lap.seconds_per_kwh.has_value());
  ASSERT_TRUE(mumps.seconds_per_kwh.has_value());
  EXPECT_NEAR(*b.budget_lap.seconds_per_kwh, *mumps.seconds_per_kwh,
              1e-4 * std::abs(*mumps.seconds_per_kwh));
  EXPECT_NEAR(b.budget_lap.iterations, mumps.iterations, 0.1 * mumps.iterations);
  RecordProperty("block_chain_iterations", std::to_string(b.budget_lap.iterations));
  RecordProperty("mumps_iterations", std::to_string(mumps.iterations));
  RecordProperty("block_chain_solve_s", std::to_string(b.budget_lap.solve_time_s));
  RecordProperty("mumps_solve_s", std::to_string(mumps.solve_time_s));
}

TEST(LtoPower, TheLapTimeDoesNotRiseWithTheBudgetOnFsg) {
  const FsgBudget& b = fsgBudget();
  ASSERT_TRUE(b.free_lap.solved()) << b.free_lap.message;
  ASSERT_TRUE(b.budget_lap.solved()) << b.budget_lap.message;
  const double free_energy = b.free_lap.energy_per_lap_kwh;
  // From the fixture's 80% on: each re-solve warm from it (a wider step took 10 s).
  double last = b.budget_lap.lap_time_s;
  for (const double share : {0.9, 1.1}) {
    SCOPED_TRACE(share);
    const LtoResult r = resolveAtBudget(b, share * free_energy, b.budget_point);
    ASSERT_TRUE(r.solved()) << r.message;
    EXPECT_LE(r.energy_per_lap_kwh, share * free_energy * (1.0 + 1e-6));
    EXPECT_LE(r.lap_time_s, last + 1e-6);
    last = r.lap_time_s;
  }
  // A budget above what the free lap takes does not bind: the free lap's time.
  EXPECT_NEAR(last, b.free_lap.lap_time_s, 1e-3);
  EXPECT_GT(b.budget_lap.lap_time_s, b.free_lap.lap_time_s + 0.1);
}

TEST(LtoPower, ABudgetNoLapCanKeepIsRefusedNamingIt) {
  LtoOptions options;
  options.nodes = 200;
  options.energy_per_lap_kwh = 0.001;
  try {
    solveLto(test::fsgTrack(), defaultVehicle(), options);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("energy_per_lap_kwh"), std::string::npos) << message;
    EXPECT_NE(message.find("0.001 kWh"), std::string::npos) << message;
  }
  options.energy_per_lap_kwh = -1.0;
  EXPECT_THROW(solveLto(test::fsgTrack(), defaultVehicle(), options), std::invalid_argument);
}

// A sweep or frontier continues from its neighbour (continueLto) and an adaptive re-plan
// re-solves (resolveLto): both refuse what a cold solve refuses, before any solve.
TEST(LtoPower, TheWarmStartedEntryPointsRefuseWhatAColdSolveRefuses) {
  LtoOptions options;
  options.nodes = 200;
  options.sensitivities = false;
  LtoSolutionPoint from;
  ASSERT_TRUE(solveLto(test::fsgTrack(), defaultVehicle(), options, {}, &from).solved());
  const auto refusal = [&](const LtoOptions& bad, const char* what) {
    for (int entry = 0; entry < 2; ++entry) {
      try {
        if (entry == 0)
          continueLto(test::fsgTrack(), defaultVehicle(), bad, from);
        else
          resolveLto(test::fsgTrack(), defaultVehicle(), bad, from);
        ADD_FAILURE() << what << ": accepted by " << (entry == 0 ? "continueLto" : "resolveLto");
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      }
    }
  };
  LtoOptions budget = options;
  budget.energy_per_lap_kwh = 0.001;
  refusal(budget, "energy_per_lap_kwh");
  LtoOptions vmax = options;
  vmax.vx_max = 0.5;
  refusal(vmax, "vx_min");
  LtoOptions iterations = options;
  iterations.max_iterations = 0;
  refusal(iterations, "max_iterations");
}

TEST(LtoPower, TheResultReportsEnergyAndThePowerSensitivities) {
  const LtoResult& r = test::fsgLto();
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_GT(r.energy_per_lap_kwh, 0.05);
  EXPECT_LT(r.energy_per_lap_kwh, 1.0);
  EXPECT_LE(r.max_accumulator_power_kw, 80.0 * (1.0 + 1e-5));
  const nlohmann::json j = ltoSummaryJson(r);
  EXPECT_DOUBLE_EQ(j.at("energy_per_lap_kwh").get<double>(), r.energy_per_lap_kwh);
  EXPECT_FALSE(j.contains("seconds_per_kwh"));  // no budget asked for
  bool power = false;
  for (const auto& p : j.at("sensitivities").at("parameters")) {
    power = power || p.at("key") == "max_power_kw";
  }
  const auto& missing = j.at("sensitivities").at("not_in_model");
  const bool listed_missing =
      std::find(missing.begin(), missing.end(), "max_power_kw") != missing.end();
  EXPECT_TRUE(power != listed_missing) << "max_power_kw is either a parameter or not in the model";
}

// The lap-time value of the power limit against central differences of re-solves at +-1%, on
// FSG with a car whose 30 kW bind on every straight. eta and P enter as their product.
TEST(LtoPower, PowerSensitivitiesMatchCentralDifferencesOnFsg) {
  VehicleParams car = defaultVehicle();
  car.max_power_kw = 30.0;
  LtoOptions options;
  options.nodes = defaultLtoNodes(test::fsgTrack(), options.scheme);
  LtoSolutionPoint point;
  const LtoResult r = solveLto(test::fsgTrack(), car, options, {}, &point);
  ASSERT_TRUE(r.solved()) << r.message;
  ASSERT_TRUE(r.sensitivities.computed);
  LtoOptions check = options;
  check.sensitivities = false;
  check.tolerance = 1e-10;
  double effect[2] = {0.0, 0.0};
  const char* keys[2] = {"max_power_kw", "drivetrain_efficiency"};
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(keys[i]);
    const ParameterSensitivity* p = nullptr;
    for (const ParameterSensitivity& s : r.sensitivities.parameters) {
      if (s.key == keys[i]) p = &s;
    }
    ASSERT_NE(p, nullptr);
    ASSERT_TRUE(p->seconds_per_percent.has_value());
    double lap[2] = {0.0, 0.0};
    for (int side = 0; side < 2; ++side) {
      VehicleParams c = car;
      double& value = i == 0 ? c.max_power_kw : c.drivetrain_efficiency;
      value *= side == 0 ? 1.01 : 0.99;
      const LtoResult q = resolveLto(test::fsgTrack(), c, check, point);
      ASSERT_TRUE(q.solved()) << q.message;
      lap[side] = q.lap_time_s;
    }
    const double fd = (lap[0] - lap[1]) / 2.0;
    EXPECT_LT(fd, -0.003) << "30 kW must bind";  // -0.0069 s when this was written
    EXPECT_NEAR(*p->seconds_per_percent, fd, 0.02 * std::abs(fd));
    effect[i] = *p->seconds_per_percent;
    RecordProperty(std::string(keys[i]) + "_s_per_percent", std::to_string(effect[i]));
    RecordProperty(std::string(keys[i]) + "_fd", std::to_string(fd));
  }
  EXPECT_NEAR(effect[0], effect[1], 1e-3 * std::abs(effect[0]));
}

}  // namespace
}  // namespace pitwall
