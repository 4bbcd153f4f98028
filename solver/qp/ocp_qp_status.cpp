#include "solver/qp/ocp_qp_status.hpp"

namespace pitwall {

const char* toString(OcpQpStatus status) {
  switch (status) {
    case OcpQpStatus::Solved:
      return "solved";
    case OcpQpStatus::MaxIterations:
      return "max_iterations";
    case OcpQpStatus::NumericalFailure:
      return "numerical_failure";
    case OcpQpStatus::InvalidProblem:
      return "invalid_problem";
  }
  return "unknown";
}

}  // namespace pitwall
