#pragma once

// One wheel's tyre forces under combined slip on the friction ellipse: the longitudinal force
// the drivetrain asks for saturates at the friction limit mu F_z (the wheel spins or locks), and
// the lateral force is what the ellipse leaves,
//   F_x = clamp(F_x,demand, -mu F_z, mu F_z),   F_y = F_y0 sqrt(1 - (F_x / (mu F_z))^2),
// with F_y0 the pure-slip Magic Formula force and mu = |D|. Physics of the tyre, not a constraint.

namespace pitwall {

struct TireForce {
  double fx = 0.0;  // [N]
  double fy = 0.0;  // [N]
};

// fy_per_load: the pure-slip F_y0 / F_z (magicFormulaPerLoad); friction: mu = |D| [-].
TireForce combinedSlipForce(double normal_load, double friction, double fy_per_load,
                            double fx_demand);

}  // namespace pitwall
