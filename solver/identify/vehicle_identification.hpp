#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/identify/motion_samples.hpp"
#include "solver/vehicle/model_kind.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// A log that cannot tell the parameters: too few usable rows, or a lap that does not excite one
// of them (no corner near the grip limit, no acceleration). The message names which and why.
class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One identified parameter, under its vehicle-file key.
struct IdentifiedParameter {
  std::string key;         // "tire_front.D", "tire_rear.D", "mass_kg"
  double nominal = 0.0;    // the vehicle file's value
  double value = 0.0;      // the least-squares value
  double std_error = 0.0;  // its standard error, widened for the residuals' autocorrelation
  double ci95_low = 0.0, ci95_high = 0.0;
};

// How well the model explains one logged acceleration, before and after.
struct ChannelFit {
  std::string name;  // "dvx_mps2", "dvy_mps2", "dr_radps2"
  double rms_nominal = 0.0;
  double rms_identified = 0.0;
  double lag1_autocorrelation = 0.0;  // of the identified residuals
};

struct VehicleIdentification {
  std::vector<IdentifiedParameter> parameters;
  std::vector<ChannelFit> channels;
  int samples = 0;
  double effective_samples = 0.0;  // samples / the autocorrelation's variance inflation
  int iterations = 0;
  VehicleParams vehicle;  // the nominal vehicle with the identified values
};

struct IdentificationOptions {
  // The equations the residuals are taken with: the car model (load transfer, aero, the wheels'
  // inertia) describes a real car's log; the paper's model lumps the wheels into the mass.
  ModelKind model = ModelKind::Car;
  int max_iterations = 30;
  std::size_t min_samples = 200;
  // A parameter whose standard error exceeds this share of its value is not determined by the
  // log: an IdentificationError rather than a value to plan with.
  double max_relative_std_error = 0.1;
};

// Least squares on the model's residuals: the grip D of each axle and the mass that make the
// model's accelerations (dv_x, dv_y, dr at each sample's state and actuator positions) closest
// to the logged ones, each channel weighted by the inverse of its residual variance. Gauss-Newton
// with step halving from the nominal values; the covariance from the weighted normal matrix at
// the optimum. The motor force, drag and yaw inertia stay the file's: the mass is what a change
// of ballast or of the motor's force per unit of command shows as.
VehicleIdentification identifyVehicle(const VehicleParams& nominal,
                                      const std::vector<MotionSample>& samples,
                                      const IdentificationOptions& options = {});

// One sample's residuals (logged minus modelled dv_x, dv_y, dr, the channels of ChannelFit) with
// the vehicle file's values and with the identified ones, in the fit's model: what a plot of the
// fit shows.
struct SampleResidual {
  double time = 0.0;  // [s]
  std::array<double, 3> nominal{};
  std::array<double, 3> identified{};
};
std::vector<SampleResidual> sampleResiduals(const VehicleParams& nominal,
                                            const VehicleIdentification& identification,
                                            const std::vector<MotionSample>& samples,
                                            ModelKind model);

}  // namespace pitwall
