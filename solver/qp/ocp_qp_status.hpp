#pragma once

namespace pitwall {

enum class OcpQpStatus {
  Solved,            // every residual below its tolerance
  MaxIterations,     // iteration cap reached; the last iterate is returned
  NumericalFailure,  // Riccati factorization failed, or NaN/Inf, or the step collapsed
  InvalidProblem,    // wrong horizon, counts out of range, non-finite data, hard lb > ub
};

const char* toString(OcpQpStatus status);

}  // namespace pitwall
