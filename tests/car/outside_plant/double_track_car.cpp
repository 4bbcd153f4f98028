#include "tests/car/outside_plant/double_track_car.hpp"

#include <algorithm>
#include <cmath>

namespace outside {
namespace {

struct Wheel {
  double x, y;   // position relative to the CoG, body frame [m]
  bool steered;  // the front wheels
  double left;   // +1 left side, -1 right side
};

double magicFormula(const Tyre& t, double E, double alpha) {
  const double b = t.B * alpha;
  return std::sin(t.C * std::atan(b - E * (b - std::atan(b))));
}

// A force that opposes rolling, faded in linearly up to `speed` so it cannot push a standing car.
double fade(double v, double speed) {
  return std::clamp(v / speed, -1.0, 1.0);
}

CarState scaled(const CarState& x, double h, const CarState& d) {
  CarState out;
  out.X = x.X + h * d.X;
  out.Y = x.Y + h * d.Y;
  out.psi = x.psi + h * d.psi;
  out.vx = x.vx + h * d.vx;
  out.vy = x.vy + h * d.vy;
  out.r = x.r + h * d.r;
  out.delta = x.delta + h * d.delta;
  out.T = x.T + h * d.T;
  out.ax = x.ax + h * d.ax;
  out.ay = x.ay + h * d.ay;
  return out;
}

}  // namespace

DoubleTrackCar::DoubleTrackCar(const CarParameters& car, const CarSettings& settings)
    : car_(car), settings_(settings) {}

CarState DoubleTrackCar::derivative(const CarState& x, const Actuation& a) const {
  const CarParameters& c = car_;
  const double L = c.wheelbase();
  const double w = c.track_width;
  const double m = c.mass;
  const Wheel wheels[4] = {{c.lf, 0.5 * w, true, 1.0},
                           {c.lf, -0.5 * w, true, -1.0},
                           {-c.lr, 0.5 * w, false, 1.0},
                           {-c.lr, -0.5 * w, false, -1.0}};

  // Normal loads from the filtered accelerations (states).
  const double down = c.downforce * x.vx * x.vx;
  const double shift_long = m * x.ax * c.cog_height / L;
  const double shift_lat = m * x.ay * c.cog_height / w;  // moved from the left to the right side
  const double axle[2] = {m * c.gravity * c.lr / L + c.aero_front * down - shift_long,
                          m * c.gravity * c.lf / L + (1.0 - c.aero_front) * down + shift_long};
  const double lat_share[2] = {c.lr / L, c.lf / L};

  const double yaw_rate_target = std::tan(x.delta) * x.vx / L;
  const double tv_split = c.torque_vectoring_gain * (yaw_rate_target - x.r) / (2.0 * w);
  const double drive = 0.25 * c.motor_force * x.T;

  double fx_body = 0.0;
  double fy_body = 0.0;
  double mz = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Wheel& wh = wheels[i];
    const int axle_index = i < 2 ? 0 : 1;
    const double fz =
        std::max(0.0, 0.5 * axle[axle_index] - wh.left * shift_lat * lat_share[axle_index]);
    const double steer = wh.steered ? x.delta : 0.0;
    const double u = x.vx - x.r * wh.y;
    const double v = x.vy + x.r * wh.x;
    const double cs = std::cos(steer);
    const double sn = std::sin(steer);
    const double v_long = u * cs + v * sn;
    const double v_lat = -u * sn + v * cs;
    const double alpha =
        std::atan(v_lat / std::max(std::abs(v_long), settings_.rolling_speed_floor));
    const Tyre& tyre = wh.steered ? c.front : c.rear;
    const double mu = std::abs(tyre.D) * settings_.grip;
    double fy = fz * tyre.D * settings_.grip * magicFormula(tyre, c.tyre_E, alpha);
    double fx = (x.T >= 0.0 ? drive : drive * fade(v_long, settings_.standstill_speed)) -
                wh.left * tv_split;
    const double cap = mu * fz;
    if (cap <= 0.0) {
      fx = fy = 0.0;
    } else {
      const double used = (fx / cap) * (fx / cap) + (fy / cap) * (fy / cap);
      if (used > 1.0) {
        const double k = 1.0 / std::sqrt(used);
        fx *= k;
        fy *= k;
      }
    }
    const double fxb = fx * cs - fy * sn;
    const double fyb = fx * sn + fy * cs;
    fx_body += fxb;
    fy_body += fyb;
    mz += wh.x * fyb - wh.y * fxb;
  }
  const double resistance = c.rolling_resistance * fade(x.vx, settings_.standstill_speed) +
                            c.drag * x.vx * std::abs(x.vx);

  CarState d;
  d.X = x.vx * std::cos(x.psi) - x.vy * std::sin(x.psi);
  d.Y = x.vx * std::sin(x.psi) + x.vy * std::cos(x.psi);
  d.psi = x.r;
  d.vx = (fx_body - resistance + m * x.vy * x.r) / (m + c.wheelMass());
  d.vy = (fy_body - m * x.vx * x.r) / m;
  d.r = mz / c.yaw_inertia;
  const double target = std::clamp(a.steering_target, -c.steering_max, c.steering_max);
  d.delta = settings_.steering_lag_s > 0.0 ? (target - x.delta) / settings_.steering_lag_s : 0.0;
  d.delta = std::clamp(d.delta, -c.steering_rate_max, c.steering_rate_max);
  d.T = settings_.motor_lag_s > 0.0 ? (a.throttle_target - x.T) / settings_.motor_lag_s : 0.0;
  d.ax = (d.vx - x.vy * x.r - x.ax) / settings_.suspension_lag_s;
  d.ay = (d.vy + x.vx * x.r - x.ay) / settings_.suspension_lag_s;
  return d;
}

void DoubleTrackCar::step(CarState& x, const Actuation& a, double h) const {
  const CarState k1 = derivative(x, a);
  const CarState k2 = derivative(scaled(x, 0.5 * h, k1), a);
  const CarState k3 = derivative(scaled(x, 0.5 * h, k2), a);
  const CarState k4 = derivative(scaled(x, h, k3), a);
  CarState next = scaled(x, h / 6.0, k1);
  next = scaled(next, h / 3.0, k2);
  next = scaled(next, h / 3.0, k3);
  next = scaled(next, h / 6.0, k4);
  // A lag of 0 is no lag: the actuator is at its set point.
  if (!(settings_.steering_lag_s > 0.0)) next.delta = a.steering_target;
  if (!(settings_.motor_lag_s > 0.0)) next.T = a.throttle_target;
  next.delta = std::clamp(next.delta, -car_.steering_max, car_.steering_max);
  x = next;
}

std::array<double, 8> DoubleTrackCar::corners(const CarState& x) const {
  const double cx = std::cos(x.psi);
  const double sx = std::sin(x.psi);
  const double hl = 0.5 * car_.length;
  const double hw = 0.5 * car_.width;
  std::array<double, 8> out{};
  const double along[4] = {hl, hl, -hl, -hl};
  const double across[4] = {hw, -hw, hw, -hw};
  for (int i = 0; i < 4; ++i) {
    out[2 * i] = x.X + along[i] * cx - across[i] * sx;
    out[2 * i + 1] = x.Y + along[i] * sx + across[i] * cx;
  }
  return out;
}

}  // namespace outside
