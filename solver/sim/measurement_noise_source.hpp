#pragma once

#include <random>

#include "solver/sim/car_state.hpp"
#include "solver/sim/sim_options.hpp"

namespace pitwall {

// Adds the configured Gaussian noise to a CarState. Owns its generator, seeded once, so a run
// is reproducible; fields with zero standard deviation draw nothing (adding noise to one field
// does not change the noise sequence of another's zero).
class MeasurementNoiseSource {
 public:
  MeasurementNoiseSource(const MeasurementNoise& noise, std::uint32_t seed);
  CarState apply(const CarState& truth);

 private:
  double draw(double stddev);

  MeasurementNoise noise_;
  std::mt19937 generator_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace pitwall
