// On a circle of constant width the minimum-lap-time line is steady-state cornering on the inner
// edge. The limit is computed here independently of the LTO: Newton on the model's steady-state
// equations at a given (n, v_x), bisection on v_x for the largest feasible speed, a scan over n.
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "solver/lto/lto_solver.hpp"
#include "solver/model/constraints.hpp"
#include "solver/model/jet.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 15.0;
constexpr double kHalfWidth = 2.0;

Track circleTrack() {
  std::vector<CenterlinePoint> pts;
  const int count = 240;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * kPi * i / count;
    pts.push_back({kRadius * std::cos(a), kRadius * std::sin(a), kHalfWidth, kHalfWidth});
  }
  return Track::fromCenterline(pts);
}

// Steady state at lateral offset n and speed vx: unknowns y = [mu, vy, r, delta, T] with
// n-dot = 0, mu-dot = 0, vx-dot = vy-dot = r-dot = 0.
std::optional<State> steadyState(const VehicleParams& p, double kappa, double n, double vx) {
  using J = Jet<5>;
  Eigen::Matrix<double, 5, 1> y;
  const double radius = 1.0 / kappa - n;
  y << 0.0, 0.0, vx / radius, std::atan(p.wheelbase() / radius), 0.1;
  for (int it = 0; it < 60; ++it) {
    ModelState<J> x{J(n),
                    J::variable(y[0], 0),
                    J(vx),
                    J::variable(y[1], 1),
                    J::variable(y[2], 2),
                    J::variable(y[3], 3),
                    J::variable(y[4], 4)};
    const ModelState<J> d = timeDerivative(p, x, ModelInput<J>{}, kappa);
    const std::array<J, 5> res = {d.n, d.mu, d.vx, d.vy, d.r};
    Eigen::Matrix<double, 5, 1> f;
    Eigen::Matrix<double, 5, 5> jac;
    for (int i = 0; i < 5; ++i) {
      f[i] = res[i].v;
      jac.row(i) = res[i].g.transpose();
    }
    if (f.norm() < 1e-11) {
      return State{n, y[0], vx, y[1], y[2], y[3], y[4]};
    }
    y -= jac.fullPivLu().solve(f);
    if (!y.allFinite()) return std::nullopt;
  }
  return std::nullopt;
}

bool feasible(const VehicleParams& p, const State& x, double half_width) {
  const auto fe = frictionEllipse(p, modelForces(p, x));
  const auto tc = trackConstraints(p, x);
  for (double v : fe) {
    if (v > 1.0) return false;
  }
  for (double v : tc) {
    if (v > half_width) return false;
  }
  return std::abs(x.delta) <= p.steering_max && x.T <= p.throttle_max && x.T >= p.throttle_min;
}

// Fastest feasible steady-state lap time at offset n (centre-line arc length / s-dot).
std::optional<double> steadyLapTime(const VehicleParams& p, double n) {
  const double kappa = 1.0 / kRadius;
  double lo = 1.0, hi = 30.0;
  std::optional<State> best;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const auto x = steadyState(p, kappa, n, mid);
    if (x && feasible(p, *x, kHalfWidth)) {
      lo = mid;
      best = x;
    } else {
      hi = mid;
    }
  }
  if (!best) return std::nullopt;
  return 2 * kPi * kRadius / progressRate(*best, kappa);
}

TEST(LtoCircle, LapTimeMatchesSteadyStateLimitOnInnerEdge) {
  const VehicleParams p = defaultVehicle();
  // Scan the lateral offset: the optimum must sit at the inner (left, kappa > 0) edge.
  double best_time = 1e9, best_n = 0.0;
  for (double n = -1.2; n <= 1.3; n += 0.01) {
    if (auto t = steadyLapTime(p, n); t && *t < best_time) {
      best_time = *t;
      best_n = n;
    }
  }
  ASSERT_LT(best_time, 1e9);
  const double inner_edge = kHalfWidth - 0.5 * p.car_width;
  EXPECT_NEAR(best_n, inner_edge, 0.06) << "steady-state optimum is not on the inner edge";

  LtoOptions opt;
  opt.nodes = 200;
  const Track track = circleTrack();
  const LtoResult r = solveLto(track, p, opt);
  ASSERT_TRUE(r.solved()) << r.message;
  // The regularisers (R, q_beta) and the heading term cost a little; 1% is the budget.
  EXPECT_NEAR(r.lap_time_s, best_time, 0.01 * best_time)
      << "LTO " << r.lap_time_s << " s vs steady-state " << best_time << " s at n = " << best_n;
  for (const RaceLinePoint& pt : r.points) {
    EXPECT_NEAR(pt.n, best_n, 0.1);
  }
  // The rows between collocation points may bulge past the edge the line rides, by well under
  // the 2 mm that triggers refinement.
  EXPECT_LT(r.max_track_violation_m, 1e-3);
  EXPECT_LT(r.max_periodicity_error, 1e-6);
}

// The car model on the same circle, judged against the physics alone: on the car model's
// friction rows each wheel's force is at most lambda |D| its load, so the whole car's at most
// lambda |D| (m g + c_down v^2), and a car on a path of radius rho needs m v^2 / rho of it. The
// fastest lap therefore takes at least 2 pi rho / v with
//   v^2 = lambda |D| g rho / (1 - lambda |D| c_down rho / m),
// rho the smallest radius the car's centre can ride (the inner edge less half the car), where
// that time is smallest while lambda |D| c_down rho / m < 1/2. The model stays above the bound
// by what the bound leaves out, measured at 4.9% when this was written: the inner wheels,
// unloaded by the lateral transfer, carry their share of the drive force against drag and the
// front tyre's drag (their friction rows bind first, and an axle's wheels share one slip angle),
// the 10 cm corridor and the regularisers. Without the downforce the same bound holds with
// c_down = 0, and the car model with downforce must beat that bound: else the aero is not in it.
double circleLapBound(const VehicleParams& p, double downforce_coefficient) {
  const double mu = p.ellipse_scale * std::max(std::abs(p.tire_front.D), std::abs(p.tire_rear.D));
  const double rho = kRadius - (kHalfWidth - 0.5 * p.car_width);
  const double aero = mu * downforce_coefficient * rho / p.mass;
  EXPECT_LT(aero, 0.5);
  return 2 * kPi * std::sqrt(rho * (1.0 - aero) / (mu * p.gravity));
}

TEST(LtoCircle, CarModelLapsNearTheSteadyStateBoundWithDownforce) {
  const VehicleParams p = defaultVehicle();
  ASSERT_GT(p.plant.downforce_coefficient, 1.0);
  const double bound = circleLapBound(p, p.plant.downforce_coefficient);
  const double without_aero = circleLapBound(p, 0.0);
  ASSERT_LT(bound, 0.93 * without_aero);

  LtoOptions opt;
  opt.nodes = 200;
  opt.model = ModelKind::Car;
  const LtoResult r = solveLto(circleTrack(), p, opt);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_EQ(r.model, ModelKind::Car);
  EXPECT_GE(r.lap_time_s, 0.999 * bound) << "faster than the grip allows";
  EXPECT_LE(r.lap_time_s, 1.06 * bound);
  EXPECT_LT(r.lap_time_s, 0.97 * without_aero) << "the downforce is not in the model";
  EXPECT_LT(r.max_track_violation_m, 1e-3);
  EXPECT_LT(r.max_periodicity_error, 1e-6);

  VehicleParams no_aero = p;
  no_aero.plant.downforce_coefficient = 0.0;
  const LtoResult flat = solveLto(circleTrack(), no_aero, opt);
  ASSERT_TRUE(flat.solved()) << flat.message;
  EXPECT_GE(flat.lap_time_s, 0.999 * without_aero) << "faster than the grip allows";
  EXPECT_LE(flat.lap_time_s, 1.06 * without_aero);
}

}  // namespace
}  // namespace pitwall
