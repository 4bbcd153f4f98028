#include "solver/sim/full_plant_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/magic_formula.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/sim/combined_slip.hpp"

namespace pitwall {
namespace {

// Loads -> forces -> accelerations -> loads converges fast: the load transfer per m/s^2 is
// m h / L (33 N) against axle loads near 1 kN. Four passes leave < 1e-6 N.
constexpr int kLoadIterations = 4;

// Below this rolling speed the slip angle's denominator is held (the tyre is a stiff damper on
// sideways sliding), and braking and rolling resistance fade out, so the car stands still at
// v = 0 and drives off from there; above it nothing changes [m/s]. At 0.5 m/s the stiffest
// lateral mode of the default car is about 540/s, 1.35 per 2.5 ms substep, inside RK4's range.
constexpr double kStandstillSpeed = 0.5;

// The axle's slip angle: the velocity's angle to the wheels, atan((v_y + l r)/v_x) - delta as
// in the model while the wheel rolls faster than kStandstillSpeed; below it from the wheel's own
// velocity with the rolling speed held at kStandstillSpeed, so a car at rest has none.
double slipAngle(double u, double v, double steer) {
  const double c = std::cos(steer);
  const double s = std::sin(steer);
  const double v_long = u * c + v * s;
  if (v_long >= kStandstillSpeed && u > 0.0) return std::atan(v / u) - steer;
  return std::atan((v * c - u * s) / kStandstillSpeed);
}

// 1 when rolling forward faster than kStandstillSpeed, falling linearly to 0 at rest (and to -1
// rolling backwards): a brake or rolling resistance holds a standing car without pushing it.
double rollingSign(double vx) {
  return std::clamp(vx / kStandstillSpeed, -1.0, 1.0);
}

void tireForces(const VehicleParams& p, const State& x, FullPlantForces& f) {
  const PlantParams& a = p.plant;
  const double fy_front_per_load = magicFormulaPerLoad(p.tire_front, a.tire_E, f.alpha_front);
  const double fy_rear_per_load = magicFormulaPerLoad(p.tire_rear, a.tire_E, f.alpha_rear);
  // 4WD with one motor per wheel: a quarter of F_M each, and the torque-vectoring moment
  // p_tv (r_t - r) asked of a left/right split d = M / (2 w) (right wheels forward turn left).
  // The inverter caps the drive force at the power limit (powertrain.hpp).
  const double motor_force = powerLimitedMotorForce(
      p, p.motor_force * x.T * (x.T < 0.0 ? rollingSign(x.vx) : 1.0), x.vx);
  const double yaw_rate_target = std::tan(x.delta) * x.vx / p.wheelbase();
  const double tv_request = p.torque_vectoring_gain * (yaw_rate_target - x.r);
  const double split = tv_request / (2.0 * a.track_width);
  const double quarter = 0.25 * motor_force;
  const TireForce fl =
      combinedSlipForce(f.loads.front_left, p.tire_front.D, fy_front_per_load, quarter - split);
  const TireForce fr =
      combinedSlipForce(f.loads.front_right, p.tire_front.D, fy_front_per_load, quarter + split);
  const TireForce rl =
      combinedSlipForce(f.loads.rear_left, p.tire_rear.D, fy_rear_per_load, quarter - split);
  const TireForce rr =
      combinedSlipForce(f.loads.rear_right, p.tire_rear.D, fy_rear_per_load, quarter + split);
  f.fx_tires = fl.fx + fr.fx + rl.fx + rr.fx;
  f.fy_front = fl.fy + fr.fy;
  f.fy_rear = rl.fy + rr.fy;
  f.tv_moment = 0.5 * a.track_width * ((fr.fx + rr.fx) - (fl.fx + rl.fx));
}

// dv_x/dt, dv_y/dt, dr/dt of the forces.
struct BodyRates {
  double vx = 0.0, vy = 0.0, r = 0.0;
};

BodyRates bodyRates(const VehicleParams& p, const State& x, const FullPlantForces& f) {
  const double sin_d = std::sin(x.delta);
  const double cos_d = std::cos(x.delta);
  // m (dv_x/dt - v_y r) = F_x - m_w dv_x/dt: the wheels' spin-up takes m_w dv_x/dt of the
  // tyre force, so the chassis sees m + m_w on v_x.
  const double fx_body = f.fx_tires - f.resistance - f.fy_front * sin_d;
  BodyRates d;
  d.vx = (fx_body + p.mass * x.vy * x.r) / (p.mass + p.plant.equivalentWheelMass());
  d.vy = (f.fy_rear + f.fy_front * cos_d - p.mass * x.vx * x.r) / p.mass;
  d.r = (f.fy_front * p.lf * cos_d - f.fy_rear * p.lr + f.tv_moment) / p.yaw_inertia;
  return d;
}

}  // namespace

FullPlantForces fullPlantForces(const VehicleParams& p, const State& x) {
  FullPlantForces f;
  f.alpha_front = slipAngle(x.vx, x.vy + p.lf * x.r, x.delta);
  f.alpha_rear = slipAngle(x.vx, x.vy - p.lr * x.r, 0.0);
  f.resistance =
      p.rolling_resistance * rollingSign(x.vx) + p.plant.drag_coefficient * x.vx * std::abs(x.vx);
  for (int pass = 0; pass < kLoadIterations; ++pass) {
    f.loads = wheelLoads(p, x.vx, f.ax, f.ay);
    tireForces(p, x, f);
    const BodyRates d = bodyRates(p, x, f);
    f.ax = d.vx - x.vy * x.r;
    f.ay = d.vy + x.vx * x.r;
  }
  return f;
}

PlantState fullPlantDerivative(const VehicleParams& p, const State& x, double kappa) {
  const FullPlantForces f = fullPlantForces(p, x);
  const BodyRates rates = bodyRates(p, x, f);
  PlantState d;
  d.s = progressRate(x, kappa);
  d.x.n = x.vx * std::sin(x.mu) + x.vy * std::cos(x.mu);
  d.x.mu = x.r - kappa * d.s;
  d.x.vx = rates.vx;
  d.x.vy = rates.vy;
  d.x.r = rates.r;
  d.x.delta = 0.0;
  d.x.T = 0.0;
  return d;
}

PlantState rk4FullPlantStep(const Track& track, const VehicleParams& p, const PlantState& state,
                            double h) {
  const auto derivative = [&](const PlantState& z) {
    return fullPlantDerivative(p, z.x, track.curvature(z.s));
  };
  const auto add = [](const PlantState& a, double scale, const PlantState& d) {
    PlantState out = a;
    out.s += scale * d.s;
    out.x.n += scale * d.x.n;
    out.x.mu += scale * d.x.mu;
    out.x.vx += scale * d.x.vx;
    out.x.vy += scale * d.x.vy;
    out.x.r += scale * d.x.r;
    return out;
  };
  const PlantState k1 = derivative(state);
  const PlantState k2 = derivative(add(state, 0.5 * h, k1));
  const PlantState k3 = derivative(add(state, 0.5 * h, k2));
  const PlantState k4 = derivative(add(state, h, k3));
  PlantState next = add(state, h / 6.0, k1);
  next = add(next, h / 3.0, k2);
  next = add(next, h / 3.0, k3);
  return add(next, h / 6.0, k4);
}

}  // namespace pitwall
