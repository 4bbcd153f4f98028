// MPC-Curv against the plant it controls: its one-step prediction is what the plant does, its
// commands respect the input boxes, and a QP it cannot solve gives the safe fallback.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;
using test::FsgSetup;

PlantState onRaceLine(const LtoResult& lto, int node) {
  const RaceLinePoint& p = lto.points[node];
  PlantState ps;
  ps.s = p.s;
  ps.x = State{p.n, p.mu, p.vx, p.vy, p.r, p.delta, p.T};
  return ps;
}

TEST(MpcCurv, OneStepPredictionIsWhatThePlantDoes) {
  const FsgSetup& f = fsg();
  ASSERT_TRUE(f.lto.solved());
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcCurv mpc(f.vehicle, ref, MpcOptions{});
  PlantState ps = onRaceLine(f.lto, 0);
  double t = 0.0;
  for (int step = 0; step < 40; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    ASSERT_TRUE(out.ok) << "step " << step;
    const State predicted = mpc.predictedStates()[1];
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
    double s = 0.0;
    const State actual = mpc.toPathState(carStateFromPlant(f.track, ps, t), s);
    // The QP's x_1 is the RK4 step linearised at the previous plan's input, so it differs from
    // the plant (10 RK4 substeps, kappa following s) by the linearisation error in the input
    // change: millimetres, and 0.1% of the speed (a wrong Jacobian is off by far more).
    EXPECT_NEAR(predicted.n, actual.n, 5e-3) << "step " << step;
    EXPECT_NEAR(predicted.mu, actual.mu, 5e-3) << "step " << step;
    EXPECT_NEAR(predicted.vx, actual.vx, 1e-3 * actual.vx) << "step " << step;
    EXPECT_NEAR(predicted.delta, actual.delta, 1e-9) << "step " << step;
    EXPECT_NEAR(predicted.T, actual.T, 1e-9) << "step " << step;
  }
}

TEST(MpcCurv, CommandsStayInsideTheInputBoxes) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromCenterline(f.track, f.line);
  MpcCurv mpc(f.vehicle, ref, MpcOptions{});
  PlantState ps;
  ps.x = State{0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0};
  double t = 0.0;
  double first_vx = ps.x.vx;
  for (int step = 0; step < 40; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    EXPECT_TRUE(out.ok);
    EXPECT_LE(std::abs(out.u.steer_rate), f.vehicle.steering_rate_max + 1e-9);
    EXPECT_LE(std::abs(out.u.throttle_rate), f.vehicle.throttle_rate_max + 1e-9);
    EXPECT_GT(out.solve_time_s, 0.0);
    EXPECT_GT(out.iterations, 0);
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
  }
  // Maximising progress on FSG's start straight means accelerating.
  EXPECT_GT(ps.x.vx, first_vx + 3.0);
}

TEST(MpcCurv, UnsolvableQpGivesTheBrakingFallback) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromCenterline(f.track, f.line);
  MpcOptions o;
  o.qp.max_iterations = 1;  // the interior point cannot converge in one step
  MpcCurv mpc(f.vehicle, ref, o);
  PlantState ps;
  ps.x = State{0.0, 0.0, 10.0, 0.0, 0.0, 0.1, 0.3};
  const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, 0.0));
  EXPECT_FALSE(out.ok);
  // No plan yet: steer back to centre and brake, at the maximum rates.
  EXPECT_LT(out.u.steer_rate, 0.0);
  EXPECT_DOUBLE_EQ(out.u.throttle_rate, -f.vehicle.throttle_rate_max);
}

}  // namespace
}  // namespace pitwall
