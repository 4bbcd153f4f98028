#include "solver/vehicle/vehicle_validation.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_schema.hpp"

namespace pitwall {
namespace {

std::string number(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string describe(const ParamRange& r, const std::string& unit) {
  const std::string u = unit == "-" ? "" : " " + unit;
  if (std::isinf(r.hi)) return std::string(r.loOpen ? "> " : ">= ") + number(r.lo) + u;
  return std::string("in ") + (r.loOpen ? "(" : "[") + number(r.lo) + ", " + number(r.hi) +
         (r.hiOpen ? ")" : "]") + u;
}

bool inside(const ParamRange& r, double x) {
  const bool aboveLo = r.loOpen ? x > r.lo : x >= r.lo;
  const bool belowHi = r.hiOpen ? x < r.hi : x <= r.hi;
  return aboveLo && belowHi;
}

void checkRange(const VehicleField& field, double x) {
  if (!std::isfinite(x)) {
    throw VehicleError(field.path, "must be a finite number, got " + number(x));
  }
  if (inside(field.range, x)) return;
  const std::string accepted = "must be " + describe(field.range, field.unit);
  if (x > field.range.unitsAbove) {
    throw VehicleError(field.path, number(x) + " looks like wrong units: " + accepted);
  }
  throw VehicleError(field.path, number(x) + " is out of range: " + accepted);
}

void checkTireShape(const std::string& key, double c) {
  // With Pitwall's slip-angle sign (alpha_F = atan((v_y + l_F r)/v_x) - delta, DESIGN.md) a
  // positive C pushes the car out of the turn; C == 0 gives no lateral force at all. Files from
  // MPCC use the opposite sign and need C negated.
  if (c >= 0.0) {
    throw VehicleError(key,
                       "must be negative and in [-2, 0) with Pitwall's slip-angle sign "
                       "(e.g. -1.38; negate C of files that use alpha = delta - atan(..)), got " +
                           number(c));
  }
}

}  // namespace

void validate(const VehicleParams& params) {
  VehicleParams copy = params;  // the field table hands out mutable references
  for (const VehicleField& field : vehicleFields()) checkRange(field, field.member(copy));

  checkTireShape("tire_front.C", params.tire_front.C);
  checkTireShape("tire_rear.C", params.tire_rear.C);
  if (params.throttle_min >= params.throttle_max) {
    throw VehicleError("throttle_min", "must be below throttle_max (" +
                                           number(params.throttle_max) + "), got " +
                                           number(params.throttle_min));
  }
  if (params.vx_min >= params.vx_max) {
    throw VehicleError("vx_min_mps", "must be below vx_max_mps (" + number(params.vx_max) +
                                         " m/s), got " + number(params.vx_min) + " m/s");
  }
}

}  // namespace pitwall
