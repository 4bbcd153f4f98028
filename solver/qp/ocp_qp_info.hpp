#pragma once

#include "solver/qp/ocp_qp_status.hpp"

namespace pitwall {

// What one solve did. Residuals are infinity norms of the final iterate.
struct OcpQpInfo {
  OcpQpStatus status = OcpQpStatus::MaxIterations;
  int iterations = 0;            // Newton (predictor-corrector) steps taken
  double stationarity = 0.0;     // gradient of the Lagrangian, incl. soft slacks
  double equality = 0.0;         // dynamics residual
  double inequality = 0.0;       // constraint value minus its interior-point slack
  double complementarity = 0.0;  // max lam * t over all active sides
  double objective = 0.0;        // cost incl. slack penalties at the final iterate
};

}  // namespace pitwall
