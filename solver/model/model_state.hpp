#pragma once

#include <array>

#include <Eigen/Core>

namespace pitwall {

// The paper's curvilinear state without the progress s: x = [n, mu, v_x, v_y, r, delta, T].
// The space-domain LTO uses s as the independent variable and MPC-Curv fixes s from its previous
// solution, so both work on this reduced state; s is carried separately where it evolves.
template <typename S>
struct ModelState {
  static constexpr int kSize = 7;
  // Positions in toArray() / a state vector.
  static constexpr int kN = 0, kMu = 1, kVx = 2, kVy = 3, kR = 4, kDelta = 5, kT = 6;
  S n{};      // lateral deviation from the reference path, positive to the left [m]
  S mu{};     // heading relative to the path tangent [rad]
  S vx{};     // longitudinal velocity in the body frame [m/s]
  S vy{};     // lateral velocity in the body frame [m/s]
  S r{};      // yaw rate [rad/s]
  S delta{};  // steering angle [rad]
  S T{};      // driver command [-], motor force C_m T

  std::array<S, kSize> toArray() const { return {n, mu, vx, vy, r, delta, T}; }
  static ModelState fromArray(const std::array<S, kSize>& a) {
    return {a[0], a[1], a[2], a[3], a[4], a[5], a[6]};
  }
  template <typename Vec>
  static ModelState fromVector(const Vec& v) {
    return {S(v[0]), S(v[1]), S(v[2]), S(v[3]), S(v[4]), S(v[5]), S(v[6])};
  }
};

// The paper's inputs u = [d delta, dT]: time rates of the physical inputs.
template <typename S>
struct ModelInput {
  static constexpr int kSize = 2;
  S steer_rate{};     // d delta / dt [rad/s]
  S throttle_rate{};  // dT / dt [1/s]
};

using State = ModelState<double>;
using Input = ModelInput<double>;
using StateVector = Eigen::Matrix<double, State::kSize, 1>;
using InputVector = Eigen::Matrix<double, Input::kSize, 1>;

inline StateVector toVector(const State& x) {
  StateVector v;
  v << x.n, x.mu, x.vx, x.vy, x.r, x.delta, x.T;
  return v;
}
inline InputVector toVector(const Input& u) {
  return InputVector(u.steer_rate, u.throttle_rate);
}
inline Input inputFromVector(const InputVector& v) {
  return {v[0], v[1]};
}

}  // namespace pitwall
