#include "solver/sim/measurement_noise_source.hpp"

#include <cmath>

#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {

MeasurementNoiseSource::MeasurementNoiseSource(const MeasurementNoise& noise, std::uint32_t seed)
    : noise_(noise), generator_(seed) {}

double MeasurementNoiseSource::draw(double stddev) {
  return stddev > 0.0 ? stddev * unit_(generator_) : 0.0;
}

CarState MeasurementNoiseSource::apply(const CarState& truth) {
  CarState m = truth;
  m.x += draw(noise_.x);
  m.y += draw(noise_.y);
  m.psi += draw(noise_.psi);
  m.psi = wrapAngle(m.psi);
  m.vx += draw(noise_.vx);
  m.vy += draw(noise_.vy);
  m.r += draw(noise_.r);
  m.delta += draw(noise_.delta);
  m.T += draw(noise_.T);
  return m;
}

}  // namespace pitwall
