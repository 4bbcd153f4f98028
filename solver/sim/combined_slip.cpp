#include "solver/sim/combined_slip.hpp"

#include <algorithm>
#include <cmath>

namespace pitwall {

TireForce combinedSlipForce(double normal_load, double friction, double fy_per_load,
                            double fx_demand) {
  const double limit = std::abs(friction) * normal_load;
  if (!(limit > 0.0)) return {};
  TireForce force;
  force.fx = std::clamp(fx_demand, -limit, limit);
  const double used = force.fx / limit;
  force.fy = normal_load * fy_per_load * std::sqrt(std::max(0.0, 1.0 - used * used));
  return force;
}

}  // namespace pitwall
