// The grip observer (solver/mpc/grip_observer.hpp): the grip the car shows, learnt from its
// measured accelerations, and MPC-Curv planning with it.
#include "solver/mpc/grip_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "solver/model/bicycle_model.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/simulator.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;

constexpr double kDt = 0.025;

VehicleParams carModel(double grip) {
  VehicleParams v = withModel(fsg().vehicle, ModelKind::Car);
  v.tire_front.D *= grip;
  v.tire_rear.D *= grip;
  return v;
}

// A slalom at 15 m/s driven by the car model with `grip` times the file's D, its states every
// period as a car's estimator would report them (RK4 in ten substeps).
template <typename Visit>
void slalom(double grip, double seconds, Visit visit) {
  const VehicleParams p = carModel(grip);
  ModelState<double> x;
  x.vx = 15.0;
  x.T = 0.15;
  double t = 0.0;
  const int steps = static_cast<int>(seconds / kDt);
  for (int k = 0; k < steps; ++k) {
    visit(CarState{t, 0.0, 0.0, 0.0, x.vx, x.vy, x.r, x.delta, x.T});
    const double h = kDt / 10.0;
    for (int sub = 0; sub < 10; ++sub) {
      const double tau = t + sub * h;
      ModelInput<double> u;
      u.steer_rate = 0.12 * 2.0 * M_PI * 0.5 * std::cos(2.0 * M_PI * 0.5 * tau);
      const auto f = [&](const ModelState<double>& s) { return timeDerivative(p, s, u, 0.0); };
      const auto add = [](ModelState<double> a, const ModelState<double>& d, double w) {
        a.vx += w * d.vx;
        a.vy += w * d.vy;
        a.r += w * d.r;
        a.delta += w * d.delta;
        a.T += w * d.T;
        return a;
      };
      const ModelState<double> k1 = f(x);
      const ModelState<double> k2 = f(add(x, k1, 0.5 * h));
      const ModelState<double> k3 = f(add(x, k2, 0.5 * h));
      const ModelState<double> k4 = f(add(x, k3, h));
      x = add(add(add(add(x, k1, h / 6.0), k2, h / 3.0), k3, h / 3.0), k4, h / 6.0);
    }
    t += kDt;
  }
}

TEST(GripObserver, LearnsTheGripOfACarThatIsItsModelFromTheStatesAlone) {
  for (const double truth : {1.0, 0.9, 0.75}) {
    GripObserver observer(carModel(1.0), kDt);
    slalom(truth, 8.0, [&](const CarState& s) { observer.add(s); });
    EXPECT_GT(observer.information(), 1000.0) << truth;
    // Within 1%: phi is the derivative at g = 1 and the car model's loads move a little with g.
    EXPECT_NEAR(observer.estimate(), truth, 0.01 * truth) << truth;
    // Below the band the controller plans margin (0.02) under what the car shows.
    EXPECT_DOUBLE_EQ(observer.belief(), truth < 0.97 ? observer.estimate() - 0.02 : 1.0) << truth;
  }
}

TEST(GripObserver, AStraightTellsNothingAndTheBeliefStaysAtOne) {
  GripObserver observer(carModel(1.0), kDt);
  for (int k = 0; k < 400; ++k) {
    observer.add(CarState{k * kDt, 0.0, 0.0, 0.0, 20.0 + 0.01 * k, 0.0, 0.0, 0.0, 0.1});
  }
  EXPECT_GT(observer.samples(), 300);  // taken, but they carry nothing
  EXPECT_LT(observer.information(), 1.0);
  EXPECT_FALSE(observer.determined());
  EXPECT_EQ(observer.estimate(), 1.0);
  EXPECT_EQ(observer.belief(), 1.0);
}

TEST(GripObserver, StatesOutOfStepAndSlowOnesGiveNoSample) {
  GripObserver observer(carModel(1.0), kDt);
  slalom(0.9, 2.0, [&](const CarState& s) { observer.add(s); });
  const int before = observer.samples();
  EXPECT_EQ(before, 80 - 4);  // one a state once five are in the window
  // A dropped message: the next four states rebuild the window before a sample.
  CarState late{2.0 + 2.0 * kDt, 0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0, 0.1};
  for (int k = 0; k < 4; ++k) {
    observer.add(late);
    late.time += kDt;
  }
  EXPECT_EQ(observer.samples(), before);
  observer.add(late);
  EXPECT_EQ(observer.samples(), before + 1);
  // A car at walking pace says little of its tyres, nor does one on the throttle.
  for (int k = 0; k < 10; ++k) {
    late.time += kDt;
    late.vx = 2.0;
    observer.add(late);
  }
  EXPECT_EQ(observer.samples(), before + 1);
  late.vx = 15.0;
  late.T = 0.5;
  for (int k = 0; k < 10; ++k) {
    late.time += kDt;
    observer.add(late);
  }
  EXPECT_EQ(observer.samples(), before + 1);
}

TEST(GripObserver, HoldsItsBeliefThroughAStraightAndReleasesItWhenTheGripReturns) {
  GripObserver observer(carModel(1.0), kDt);
  double t = 0.0;
  slalom(0.85, 8.0, [&](CarState s) {
    observer.add(s);
    t = s.time;
  });
  const double learnt = observer.belief();
  EXPECT_NEAR(learnt, 0.85 - 0.02, 0.01);
  // 30 s of straight on the throttle (no sample at all): the sums forget in time, the estimate
  // is no longer determined, the belief holds.
  const int samples_before = observer.samples();
  const double information_before = observer.information();
  for (int k = 1; k <= 1200; ++k) {
    observer.add(CarState{t + k * kDt, 0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0, 0.5});
  }
  EXPECT_EQ(observer.samples(), samples_before);
  EXPECT_NEAR(observer.information(), information_before * std::exp(-30.0 / 4.0),
              1e-6 * information_before);
  EXPECT_FALSE(observer.determined());
  EXPECT_EQ(observer.estimate(), 1.0);
  EXPECT_NEAR(observer.belief(), learnt, 0.005);  // the straight's first windows still turn
  // The grip comes back (the tyres warm up): the belief returns to 1.
  const double resume = t + 1201 * kDt;
  slalom(1.0, 12.0, [&](CarState s) {
    s.time += resume;
    observer.add(s);
  });
  EXPECT_GT(observer.estimate(), 0.985);
  EXPECT_EQ(observer.belief(), 1.0);
}

TEST(GripObserver, ADropoutForgetsAsMuchAsItLastedAndTheNextCornerMustBeSeenAgain) {
  GripObserver observer(carModel(1.0), kDt);
  double t = 0.0;
  slalom(0.85, 8.0, [&](const CarState& s) {
    observer.add(s);
    t = s.time;
  });
  ASSERT_TRUE(observer.determined());
  const double information = observer.information();
  // The controller was reset (a stop) and the next state comes 20 s later.
  observer.restartWindow();
  observer.add(CarState{t + 20.0, 0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0, 0.1});
  EXPECT_NEAR(observer.information(), information * std::exp(-20.0 / 4.0), 1e-6 * information);
  EXPECT_FALSE(observer.determined());
  // The next corner is determined again only after min_samples (40) of its own samples.
  int samples_to_determine = 0;
  const double resume = t + 20.0 + kDt;
  const int start_samples = observer.samples();
  slalom(0.85, 8.0, [&](CarState s) {
    s.time += resume;
    observer.add(s);
    if (samples_to_determine == 0 && observer.determined()) {
      samples_to_determine = observer.samples() - start_samples;
    }
  });
  EXPECT_GE(samples_to_determine, 40);
}

TEST(GripObserver, AGlitchOrANonFiniteStateDoesNotMoveTheEstimate) {
  // The same slalom twice, the second time with one state of each kind of bad estimate in it:
  // v_y 5 m/s off for one period (a glitch), NaN, and absurdly large but finite.
  const auto run = [](bool bad) {
    GripObserver observer(carModel(1.0), kDt);
    int k = 0;
    slalom(0.9, 8.0, [&](CarState s) {
      ++k;
      if (bad && k == 120) s.vy += 5.0;
      if (bad && k == 160) s.r = std::nan("");
      if (bad && k == 200) s.vy = 1e300;
      observer.add(s);
    });
    return observer;
  };
  const GripObserver clean = run(false);
  const GripObserver glitched = run(true);
  // Each bad state spoils at most the five windows it is in (a glitch in a window's middle
  // enters only the model's side, which may stay within the gate).
  EXPECT_GE(clean.samples() - glitched.samples(), 10);
  EXPECT_LE(clean.samples() - glitched.samples(), 15);
  EXPECT_NEAR(glitched.estimate(), clean.estimate(), 0.002);
  EXPECT_TRUE(std::isfinite(glitched.information()));
  EXPECT_NEAR(glitched.estimate(), 0.9, 0.01);
}

TEST(GripObserver, AWrongSampleCannotTakeTheBeliefBelowItsFloor) {
  GripObserver observer(carModel(1.0), kDt);
  slalom(0.5, 8.0, [&](const CarState& s) { observer.add(s); });
  EXPECT_LT(observer.estimate(), 0.6);
  EXPECT_EQ(observer.belief(), GripObserverSettings{}.min_belief);
}

// The judge is the full plant (per-wheel loads, combined slip, lags, dead time, noise), not the
// observer's model: with 10% less grip than the file says the observer finds it within a lap and
// the controller plans with it; with the file's grip the belief stays 1 and the lap is the one
// the controller drives without the observer, to the bit. The line is the fixture's (the paper
// model's LTO on 300 nodes), which the car-model controller does not lap fast: the test is of
// the observer, not of the lap time.
ClosedLoopOptions flyingFullPlantLap(bool observe) {
  ClosedLoopOptions o = test::fullPlantLap(ActuatorInput::Targets, 40.0);
  o.mpc.model = ModelKind::Car;
  o.mpc.grip_observer = observe;
  o.sim.seed = 1;
  return o;
}

TEST(MpcGripObserver, OnWithTheCarModelOffWithThePapersUnlessSet) {
  MpcOptions o;
  EXPECT_FALSE(gripObserverOf(o));
  o.model = ModelKind::Car;
  EXPECT_TRUE(gripObserverOf(o));
  o.grip_observer = false;
  EXPECT_FALSE(gripObserverOf(o));
  const ReferencePath ref = ReferencePath::fromRaceLine(fsg().line, fsg().track);
  EXPECT_EQ(MpcCurv(fsg().vehicle, ref, o).gripObserver(), nullptr);
  o.grip_observer.reset();
  EXPECT_NE(MpcCurv(fsg().vehicle, ref, o).gripObserver(), nullptr);
}

// MPC-Curv on the full plant with `plant` for one flying FSG lap, the grip it planned with at
// each step recorded.
struct ObservedLap {
  SimResult result;
  double lowest_planned_grip = 1.0;
  double first_below_s = -1.0;  // when it first planned with less than the file's grip
  double final_estimate = 0.0;
  double final_planned_grip = 0.0;
  // What a controller for the next race line (continueCommandsOf) plans with, of the same
  // believed grip and of another one.
  double next_line_planned_grip = 0.0;
  double other_belief_planned_grip = 0.0;
};

ObservedLap observedLap(const VehicleParams& plant, bool observe) {
  const test::FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  const ClosedLoopOptions o = flyingFullPlantLap(observe);
  MpcCurv mpc(f.vehicle, ref, o.mpc);
  struct Recording : Controller {
    MpcCurv& mpc;
    ObservedLap& lap;
    Recording(MpcCurv& m, ObservedLap& l) : mpc(m), lap(l) {}
    ControlOutput control(const CarState& state) override {
      ControlOutput out = mpc.control(state);
      if (mpc.plannedGripScale() < 1.0 && lap.first_below_s < 0.0) lap.first_below_s = state.time;
      lap.lowest_planned_grip = std::min(lap.lowest_planned_grip, mpc.plannedGripScale());
      return out;
    }
    void reset() override { mpc.reset(); }
    void prepare(const CarState& expected) override { mpc.prepare(expected); }
  };
  ObservedLap lap;
  Recording recording(mpc, lap);
  SimOptions sim = o.sim;
  sim.model = o.mpc.model;
  sim.start = StartMode::Flying;
  // runClosedLoop's flying start, for the car that drives.
  sim.initial_state = flyingStart(f.line, plant, longitudinalModelOf(sim));
  lap.result = runSimulation(f.track, plant, recording, sim);
  lap.final_estimate = mpc.gripObserver() ? mpc.gripObserver()->estimate() : 1.0;
  lap.final_planned_grip = mpc.plannedGripScale();
  MpcCurv next_line(f.vehicle, ref, o.mpc);
  next_line.continueCommandsOf(mpc);
  lap.next_line_planned_grip = next_line.plannedGripScale();
  MpcOptions other = o.mpc;
  other.grip_scale = 0.8;
  MpcCurv other_belief(f.vehicle, ref, other);
  other_belief.continueCommandsOf(mpc);
  lap.other_belief_planned_grip = other_belief.plannedGripScale();
  return lap;
}

TEST(MpcGripObserver, LearnsTenPercentLessGripOnTheFullPlantWithinALap) {
  VehicleParams weaker = fsg().vehicle;
  weaker.tire_front.D *= 0.9;
  weaker.tire_rear.D *= 0.9;
  const ObservedLap lap = observedLap(weaker, true);
  ASSERT_EQ(lap.result.status, SimStatus::Completed) << lap.result.message;
  EXPECT_NEAR(lap.final_estimate, 0.9, 0.03);
  EXPECT_NEAR(lap.final_planned_grip, lap.final_estimate - 0.02, 1e-12);
  EXPECT_GT(lap.first_below_s, 0.0);
  // Learnt within the lap (21 s): the observer takes samples only where |T| <= 0.15, which on
  // this line (the paper model's) the car holds long enough first at about 13 s.
  EXPECT_LT(lap.first_below_s, 18.0);
  EXPECT_LE(lap.result.max_track_violation_m, 0.1);
  // runClosedLoop (pitwall sim, sim jobs) reports the same in the result.
  ClosedLoopOptions through = flyingFullPlantLap(true);
  through.plant_vehicle = weaker;
  const SimResult reported = runClosedLoop(fsg().track, fsg().vehicle, fsg().line, through);
  ASSERT_TRUE(reported.learnt_grip.has_value());
  EXPECT_EQ(reported.learnt_grip->planned_grip_scale, lap.final_planned_grip);
  EXPECT_EQ(reported.learnt_grip->estimate, lap.final_estimate);
  EXPECT_GT(reported.learnt_grip->samples, 40);
  EXPECT_TRUE(reported.learnt_grip->determined);
  // The next race line keeps what was learnt; a controller told another grip keeps its own.
  EXPECT_EQ(lap.next_line_planned_grip, lap.final_planned_grip);
  EXPECT_EQ(lap.other_belief_planned_grip, 0.8);
  std::printf("grip 0.9: estimate %.4f, below 1 from t = %.2f s, lap %.3f s, excess %.3f m\n",
              lap.final_estimate, lap.first_below_s, lap.result.lap_times_s[0],
              lap.result.max_track_violation_m);
}

TEST(MpcGripObserver, AtTheFilesGripTheBeliefStaysOneAndTheLapIsUnchanged) {
  const ObservedLap with = observedLap(fsg().vehicle, true);
  ASSERT_EQ(with.result.status, SimStatus::Completed) << with.result.message;
  EXPECT_EQ(with.lowest_planned_grip, 1.0);
  EXPECT_NEAR(with.final_estimate, 1.0, 0.03);
  const ObservedLap without = observedLap(fsg().vehicle, false);
  ASSERT_EQ(without.result.status, SimStatus::Completed) << without.result.message;
  ASSERT_EQ(with.result.lap_times_s.size(), without.result.lap_times_s.size());
  EXPECT_EQ(with.result.lap_times_s[0], without.result.lap_times_s[0]);
  std::printf("grip 1.0: estimate %.4f, lowest planned %.4f, lap %.3f s\n", with.final_estimate,
              with.lowest_planned_grip, with.result.lap_times_s[0]);
}

}  // namespace
}  // namespace pitwall
