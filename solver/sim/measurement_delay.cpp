#include "solver/sim/measurement_delay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pitwall {

MeasurementDelay::MeasurementDelay(double latency_s, double h) {
  if (!(h > 0.0) || !(latency_s >= 0.0)) {
    throw std::invalid_argument("MeasurementDelay: latency >= 0 and substep > 0");
  }
  buffer_.resize(static_cast<std::size_t>(std::lround(latency_s / h)) + 1);
}

void MeasurementDelay::reset(const CarState& car) {
  std::fill(buffer_.begin(), buffer_.end(), car);
  head_ = 0;
}

void MeasurementDelay::push(const CarState& car) {
  buffer_[head_] = car;
  head_ = (head_ + 1) % buffer_.size();
}

}  // namespace pitwall
