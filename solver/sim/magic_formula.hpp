#pragma once

// The full Magic Formula for the lateral force per unit of normal load (pure slip),
//   F_y / F_z = D sin(C atan(B a - E (B a - atan(B a)))),
// which is fssim's y = D sin(C atan(B (1 - E) x + E atan(B x))) rearranged. With E = 0 it is the
// paper's simplified Pacejka (solver/model/bicycle_model.hpp). Written over the scalar type.

#include <cmath>

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

template <typename S>
S magicFormulaPerLoad(const TireParams& tire, double E, const S& alpha) {
  using std::atan;
  using std::sin;
  const S b_alpha = tire.B * alpha;
  return tire.D * sin(tire.C * atan(b_alpha - E * (b_alpha - atan(b_alpha))));
}

}  // namespace pitwall
