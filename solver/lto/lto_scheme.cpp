#include "solver/lto/lto_scheme.hpp"

#include <stdexcept>

namespace pitwall {

LtoScheme parseLtoScheme(const std::string& name) {
  if (name == "euler") return LtoScheme::Euler;
  if (name == "hermite-simpson") return LtoScheme::HermiteSimpson;
  throw std::invalid_argument("unknown scheme '" + name +
                              "': use hermite-simpson (default) or euler (the paper's)");
}

const char* toString(LtoScheme scheme) {
  switch (scheme) {
    case LtoScheme::Euler:
      return "euler";
    case LtoScheme::HermiteSimpson:
      return "hermite-simpson";
  }
  return "hermite-simpson";
}

const SchemeTable& schemeTable(LtoScheme scheme) {
  // x_{k+1} - x_k - ds f_k = 0
  static const SchemeTable euler = [] {
    SchemeTable t;
    t.points_per_interval = 1;
    t.defect_blocks = 1;
    t.block[0] = {2, {{{0, -1.0, -1.0}, {1, 1.0, 0.0}, {}}}};
    t.quadrature = {1.0, 0.0, 0.0};
    t.per_node_regularization = true;
    return t;
  }();
  // Interpolation: x_m - (x_k + x_{k+1})/2 - ds/8 (f_k - f_{k+1}) = 0 (the cubic's midpoint)
  // Simpson:       x_{k+1} - x_k - ds/6 (f_k + 4 f_m + f_{k+1}) = 0
  // Cost by Simpson's rule: each node carries 1/6 from both sides, the midpoint 4/6.
  static const SchemeTable hermite_simpson = [] {
    SchemeTable t;
    t.points_per_interval = 2;
    t.defect_blocks = 2;
    t.block[0] = {3, {{{0, -0.5, -0.125}, {1, 1.0, 0.0}, {2, -0.5, 0.125}}}};
    t.block[1] = {3, {{{0, -1.0, -1.0 / 6.0}, {1, 0.0, -4.0 / 6.0}, {2, 1.0, -1.0 / 6.0}}}};
    t.quadrature = {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
    return t;
  }();
  switch (scheme) {
    case LtoScheme::Euler:
      return euler;
    case LtoScheme::HermiteSimpson:
      return hermite_simpson;
  }
  return hermite_simpson;
}

}  // namespace pitwall
