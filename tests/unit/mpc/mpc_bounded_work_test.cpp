// Bounded work per control step and delay compensation: no step uses more QP iterations than
// the cap; the plan starts from the measured state rolled forward through the
// commands in flight, exactly as the controller's own RK4 step would move it.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "solver/mpc/inputs_in_flight.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/mpc/rk4_step.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/simulator.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;
using test::FsgSetup;

// The first reply included: prepare() builds the first plan at start-up (uncapped), and from the
// first state on every step keeps to its cap.
TEST(MpcBoundedWork, NoStepExceedsTheQpIterationCap) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcOptions options;
  options.qp_iterations_per_step = 6;           // far below what the steps want (10 median)
  options.recovery_qp_iterations_per_step = 9;  // the step after a failed one restarts the plan
  MpcCurv mpc(f.vehicle, ref, options);
  PlantState ps = plantFromCarState(f.track, flyingStart(f.line, f.vehicle));
  mpc.prepare(carStateFromPlant(f.track, ps, 0.0));
  double t = 0.0;
  int capped_steps = 0;
  int recovery_steps = 0;
  bool previous_ok = true;
  for (int step = 0; step < 40; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    {
      const int cap = previous_ok ? 6 : 9;
      EXPECT_LE(out.iterations, cap) << "step " << step;
      capped_steps += out.iterations == 6 ? 1 : 0;
      recovery_steps += previous_ok ? 0 : 1;
    }
    previous_ok = out.ok;
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
  }
  EXPECT_GT(capped_steps, 0);    // the cap was what stopped them
  EXPECT_GT(recovery_steps, 0);  // and the recovery cap was exercised
  std::printf("[ mpc ] %d capped steps, %d recovery steps of 40\n", capped_steps, recovery_steps);
}

TEST(MpcBoundedWork, InputsInFlightRollTheStateForwardWithTheModel) {
  const FsgSetup& f = fsg();
  const VehicleParams& p = f.vehicle;
  InputsInFlight in_flight(2);
  const Input older{0.4, 3.0}, newer{-0.2, -1.0};
  in_flight.push({9.0, 9.0});  // pushed out by the next two
  in_flight.push(older);
  in_flight.push(newer);
  const State x{0.2, 0.03, 12.0, 0.1, 0.3, 0.05, 0.2};
  const double s0 = 20.0;
  double s = s0;
  const State predicted = in_flight.predict(p, f.track, x, s, 0.025);
  // By hand: oldest first; the throttle rate is 0 (the measured T already contains it).
  const auto first = rk4Step(p, x, Input{older.steer_rate, 0.0}, f.track.curvature(s0), 0.025);
  const double s1 = s0 + first.progress;
  const auto second =
      rk4Step(p, first.next, Input{newer.steer_rate, 0.0}, f.track.curvature(s1), 0.025);
  EXPECT_NEAR(predicted.n, second.next.n, 1e-12);
  EXPECT_NEAR(predicted.vx, second.next.vx, 1e-12);
  EXPECT_NEAR(predicted.delta, x.delta + 0.025 * (older.steer_rate + newer.steer_rate), 1e-12);
  EXPECT_EQ(predicted.T, x.T);
  EXPECT_NEAR(s, s1 + second.progress, 1e-12);
  InputsInFlight none(0);
  double s_none = s0;
  const State same = none.predict(p, f.track, x, s_none, 0.025);
  EXPECT_EQ(same.n, x.n);
  EXPECT_EQ(s_none, s0);
}

// With a steering lag the wheels follow each step's command ramp through the lag, so the rollout
// steers less than the rates sent; the commanded angle is what they are heading to.
TEST(MpcBoundedWork, InputsInFlightRollTheSteeringThroughItsLag) {
  const FsgSetup& f = fsg();
  const VehicleParams& p = f.vehicle;
  InputsInFlight in_flight(2);
  const Input older{0.4, 3.0}, newer{-0.2, -1.0};
  in_flight.push(older);
  in_flight.push(newer);
  const State x{0.2, 0.03, 12.0, 0.1, 0.3, 0.05, 0.2};
  const double dt = 0.025, tau = 0.03, s0 = 20.0;
  // The wheels 0.01 rad behind the command before the two steps in flight.
  const double commanded = x.delta + 0.01 + dt * (older.steer_rate + newer.steer_rate);
  double s = s0;
  const State predicted =
      in_flight.predict(p, f.track, x, s, dt, tau, commanded, ActuatorInput::Rates);
  // By hand: the lag driven by the ramp c + rate t, over each step.
  const double decay = std::exp(-dt / tau);
  double c = x.delta + 0.01, delta = x.delta;
  for (const Input& u : {older, newer}) {
    const double lead = u.steer_rate * tau;
    delta = c + dt * u.steer_rate - lead + (delta - c + lead) * decay;
    c += dt * u.steer_rate;
  }
  EXPECT_NEAR(predicted.delta, delta, 1e-12);
  EXPECT_GT(commanded - predicted.delta, 0.0);  // still behind its command
  double s_plain = s0;
  const State plain =
      in_flight.predict(p, f.track, x, s_plain, dt, 0.0, commanded, ActuatorInput::Rates);
  double s_same = s0;
  const State same = in_flight.predict(p, f.track, x, s_same, dt);
  EXPECT_EQ(plain.delta, same.delta);  // no lag: the plain rollout
  EXPECT_EQ(plain.n, same.n);
  // A car that takes targets holds each step's end value from its start: by hand, the lag of a
  // step input, c_next + (delta - c_next) exp(-dt / tau).
  double s_targets = s0;
  const State targets =
      in_flight.predict(p, f.track, x, s_targets, dt, tau, commanded, ActuatorInput::Targets);
  double held = x.delta + 0.01, wheel = x.delta;
  for (const Input& u : {older, newer}) {
    held += dt * u.steer_rate;
    wheel = held + (wheel - held) * decay;
  }
  EXPECT_NEAR(targets.delta, wheel, 1e-12);
  EXPECT_NE(targets.delta, predicted.delta);
}

}  // namespace
}  // namespace pitwall
