// The MPC-size instance of tests/unit/qp/ocp_qp_test_solvers.hpp (the largest: a file of its own,
// so the two cores build it beside the small ones).
#include "tests/unit/qp/ocp_qp_test_solvers.hpp"

namespace pitwall {

template class OcpQpSolver<7, 2, 8>;

}  // namespace pitwall
