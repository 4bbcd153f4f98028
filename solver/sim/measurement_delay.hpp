#pragma once

#include <vector>

#include "solver/sim/car_state.hpp"

namespace pitwall {

// State-estimation latency: what the controller receives is the sensed state of `latency` ago,
// rounded to whole substeps of h. A ring buffer sized once; push() does not allocate.
class MeasurementDelay {
 public:
  MeasurementDelay(double latency_s, double h);

  void reset(const CarState& car);  // as if the car had been in this state forever
  void push(const CarState& car);   // the state sensed after one more substep
  const CarState& delayed() const { return buffer_[head_]; }
  int delaySubsteps() const { return static_cast<int>(buffer_.size()) - 1; }

 private:
  std::vector<CarState> buffer_;
  std::size_t head_ = 0;  // the oldest entry, overwritten by the next push
};

}  // namespace pitwall
