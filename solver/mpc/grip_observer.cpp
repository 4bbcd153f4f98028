#include "solver/mpc/grip_observer.hpp"

#include <algorithm>
#include <cmath>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/model_state.hpp"
#include "solver/vehicle/tyre_grip.hpp"

namespace pitwall {
namespace {

// The lateral and yaw accelerations of `p` at a sample's state, the actuators where the state
// reports them.
struct Accelerations {
  double dvy = 0.0, dr = 0.0;
};

Accelerations modelAccelerations(const VehicleParams& p, const CarState& c) {
  const ModelState<double> d = measuredStateDerivative(p, c.vx, c.vy, c.r, c.delta, c.T);
  return {d.vy, d.r};
}

constexpr double kGripStep = 1e-3;  // of g, for phi by central differences

}  // namespace

GripObserver::GripObserver(const VehicleParams& model, double dt,
                           const GripObserverSettings& settings)
    : model_(model),
      model_up_(withTyreGripScaled(model, 1.0 + kGripStep)),
      model_down_(withTyreGripScaled(model, 1.0 - kGripStep)),
      dt_(dt),
      settings_(settings),
      yaw_weight_(model.yaw_inertia / (model.mass * 0.5 * (model.lf + model.lr))) {}

GripObserver::ModelPoint GripObserver::modelPoint(const CarState& c) const {
  ModelPoint m;
  m.time = c.time;
  m.vx = c.vx;
  m.vy = c.vy;
  m.r = c.r;
  // A window with a state on the throttle, or slow, gives no sample: no model evaluations.
  if (!(c.vx >= settings_.min_speed_mps) || !(std::fabs(c.T) <= settings_.max_throttle)) return m;
  const Accelerations up = modelAccelerations(model_up_, c);
  const Accelerations down = modelAccelerations(model_down_, c);
  const Accelerations at = modelAccelerations(model_, c);
  m.a_vy = at.dvy;
  m.a_r = at.dr;
  m.phi_vy = (up.dvy - down.dvy) / (2.0 * kGripStep);
  m.phi_r = (up.dr - down.dr) / (2.0 * kGripStep);
  m.usable = std::isfinite(m.a_vy) && std::isfinite(m.a_r) && std::isfinite(m.phi_vy) &&
             std::isfinite(m.phi_r) && std::isfinite(c.vy) && std::isfinite(c.r);
  return m;
}

void GripObserver::add(const CarState& state) {
  // The sums forget with time, whether or not this state gives a sample and across a restarted
  // window (a stop, a gap in the states): an old corner does not keep its weight through a
  // straight or a dropout.
  if (has_last_time_) {
    const double elapsed = state.time - last_time_;
    if (elapsed > 0.0 && std::isfinite(elapsed)) {
      const double keep = std::exp(-elapsed / settings_.time_constant_s);
      s_pp_ *= keep;
      s_py_ *= keep;
    }
  }
  if (std::isfinite(state.time)) {
    last_time_ = state.time;
    has_last_time_ = true;
  }
  // Once the sums no longer tell the grip, the count starts again: the next corner's first
  // windows (a turn-in, which reads low) must not decide alone.
  if (s_pp_ < settings_.min_information) recent_samples_ = 0;
  if (count_ > 0) {
    const double step = state.time - window_[4].time;
    if (!(std::fabs(step - dt_) <= settings_.spacing_tolerance * dt_)) count_ = 0;
  }
  for (int i = 0; i < 4; ++i) window_[i] = window_[i + 1];
  window_[4] = modelPoint(state);
  count_ = std::min(count_ + 1, 5);
  if (count_ == 5) addSample();
  // Without enough of it the belief stays what the last evidence made it: a straight, a stretch
  // on the throttle or a stop says nothing of the grip.
  if (!determined()) return;
  const double g = estimate();
  const double planned = std::clamp(g - settings_.margin, settings_.min_belief, 1.0);
  if (belief_ == 1.0) {
    if (g < settings_.act_below) belief_ = planned;
  } else {
    belief_ = g > settings_.release_above ? 1.0 : planned;
  }
}

void GripObserver::addSample() {
  for (const ModelPoint& m : window_) {
    if (!m.usable) return;
  }
  // Simpson's rule over the four periods, divided by their length: mean accelerations.
  constexpr std::array<double, 5> kSimpson = {1.0 / 12, 4.0 / 12, 2.0 / 12, 4.0 / 12, 1.0 / 12};
  double a_vy = 0.0, a_r = 0.0, phi_vy = 0.0, phi_r = 0.0;
  for (int i = 0; i < 5; ++i) {
    a_vy += kSimpson[i] * window_[i].a_vy;
    a_r += kSimpson[i] * window_[i].a_r;
    phi_vy += kSimpson[i] * window_[i].phi_vy;
    phi_r += kSimpson[i] * window_[i].phi_r;
  }
  const double span = window_[4].time - window_[0].time;
  const double dvy = (window_[4].vy - window_[0].vy) / span;
  const double dr = (window_[4].r - window_[0].r) / span;
  // y - a0, with a0 = a(1) - phi: what the tyres' lateral forces gave, per unit of g.
  const double y_vy = dvy - (a_vy - phi_vy);
  const double y_r = dr - (a_r - phi_r);
  const double w = yaw_weight_ * yaw_weight_;
  // A sample the model at g = 1 (the grip it was given) misses by more than max_residual_mps2
  // is a glitch of the estimator (a jump of v_y or r), not a tyre: what one sample can add to
  // the sums is bounded.
  const double miss_vy = y_vy - phi_vy;
  const double miss_r = y_r - phi_r;
  const double miss2 = miss_vy * miss_vy + w * miss_r * miss_r;
  if (!(miss2 <= settings_.max_residual_mps2 * settings_.max_residual_mps2)) return;
  const double pp = phi_vy * phi_vy + w * phi_r * phi_r;
  const double py = phi_vy * y_vy + w * phi_r * y_r;
  if (!std::isfinite(pp) || !std::isfinite(py)) return;
  s_pp_ += pp;
  s_py_ += py;
  ++samples_;
  ++recent_samples_;
}

bool GripObserver::determined() const {
  return s_pp_ >= settings_.min_information && recent_samples_ >= settings_.min_samples &&
         std::isfinite(s_py_ / s_pp_);
}

double GripObserver::estimate() const {
  return determined() ? s_py_ / s_pp_ : 1.0;
}

}  // namespace pitwall
