// The shifted plan's new last stage. A real-time iteration solves one QP a step from the previous
// plan shifted by a step, so the new last stage's input is a guess. Repeating its predecessor's
// braking hands each step a tail that brakes further than anything asks, and one proximal QP a
// step does not lift it (Sochi's long left-hander, docs/mpc.md); the driver's throttle
// (MpcOptions::tail, MpcTail::DriverThrottle) does, with or without the driver's steering. Judged
// against the plan the same controller converges to for the same state (prepare()).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;

constexpr double kZoneStart = 10.0;  // [m] along the line
constexpr double kZoneEnd = 25.0;
constexpr double kZoneSpeed = 6.0;  // [m/s]

// FSG's line with a slow zone on its start straight: 6 m/s over 15 m, then the line's profile,
// which accelerates. The car arrives at 22 m/s, so every plan brakes into the zone, and the plan
// ends inside it while the car is still far above 6 m/s: nothing but the terminal bound asks
// the plan's end to be slower than the line, and nothing asks it to be slower than the bound.
RaceLine withSlowZone(RaceLine line) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line.s[i] > kZoneStart && line.s[i] < kZoneEnd)
      line.vx[i] = std::min(line.vx[i], kZoneSpeed);
  }
  return line;
}

// The largest difference of the running plan's end speed from the converged plan's for the same
// state, over the steps whose plan ends inside the zone.
struct TailRun {
  double max_difference = 0.0;  // [m/s]
  int steps_in_zone = 0;
};

TailRun brakeIntoTheZone(const ReferencePath& ref, MpcTail tail) {
  const auto& f = fsg();
  MpcOptions o;  // the paper's set-up on its own model: no delay, the model plant
  o.tail = tail;
  MpcCurv mpc(f.vehicle, ref, o);
  PlantState ps;
  const RaceLinePoint& start = f.lto.points.front();
  ps.x = State{start.n, start.mu, start.vx, 0.0, 0.0, 0.0, 0.0};
  TailRun run;
  double t = 0.0;
  for (int step = 0; step < 40; ++step) {
    const CarState car = carStateFromPlant(f.track, ps, t);
    const ControlOutput out = mpc.control(car);
    EXPECT_TRUE(out.ok) << "step " << step;
    const double s_end = std::fmod(mpc.predictedProgress().back(), ref.length());
    // Three metres inside the zone's end: the converged plan, faster, ends past it sooner.
    if (s_end > kZoneStart + 2.0 && s_end < kZoneEnd - 3.0) {
      // The controller's converged answer for this state: a plan prepared for it (8 SQP
      // iterations from a rollout, uncapped; 60 give the same end speed within 0.01 m/s).
      MpcCurv converged(f.vehicle, ref, o);
      converged.prepare(car);
      EXPECT_TRUE(converged.control(car).ok);
      const double difference =
          mpc.predictedStates().back().vx - converged.predictedStates().back().vx;
      run.max_difference = std::max(run.max_difference, std::abs(difference));
      ++run.steps_in_zone;
    }
    ps = stepPlant(f.track, f.vehicle, ps, out.u, o.dt, 10);
    t += o.dt;
  }
  return run;
}

// The converged plans end at the zone's 6 m/s (the terminal bound) once the car is slow enough
// to meet it. With the driver's input as the new last stage the running plans end there too;
// repeating the last stage's braking sinks their end step by step to the terminal floor (0.6
// of the bound, 3.6 m/s) and holds it there, 2.4 m/s below the converged plan.
TEST(MpcShiftedPlan, ABrakingTailComesBackUpToTheConvergedPlan) {
  const RaceLine line = withSlowZone(fsg().line);
  const ReferencePath ref = ReferencePath::fromRaceLine(line, fsg().track);
  // The driver's throttle and the driver's whole input lift the tail.
  for (const MpcTail tail : {MpcTail::DriverThrottle, MpcTail::Driver}) {
    const TailRun driver = brakeIntoTheZone(ref, tail);
    ASSERT_GE(driver.steps_in_zone, 15);
    EXPECT_LT(driver.max_difference, 0.1);
  }
  // The repeated stage (the default) on the same case: the test sees the fixed point.
  const TailRun repeat = brakeIntoTheZone(ref, MpcTail::Repeated);
  ASSERT_GE(repeat.steps_in_zone, 15);
  EXPECT_GT(repeat.max_difference, 1.5);
}

}  // namespace
}  // namespace pitwall
