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

// The slip angle where |F_y| peaks (the atan's argument reaches tan(pi / (2|C|))), > 0. With
// E = 0: tan(pi / (2|C|)) / B. |C| <= 1 has no peak below pi/2: then pi/2.
inline double magicFormulaPeakSlip(const TireParams& tire, double E) {
  const double c = std::abs(tire.C);
  if (!(c > 1.0) || !(tire.B > 0.0)) return 1.5707963267948966;
  const double target = std::tan(1.5707963267948966 / c);
  if (E == 0.0) return target / tire.B;
  // B a - E (B a - atan(B a)) rises monotonically in a for E < 1: bisect on x = B a.
  double lo = 0.0;
  double hi = 1.0;
  const auto argument = [E](double x) { return x - E * (x - std::atan(x)); };
  while (argument(hi) < target && hi < 1e6) hi *= 2.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (argument(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / tire.B;
}

}  // namespace pitwall
