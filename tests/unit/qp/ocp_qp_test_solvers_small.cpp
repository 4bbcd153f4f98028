// The small instances of tests/unit/qp/ocp_qp_test_solvers.hpp.
#include "tests/unit/qp/ocp_qp_test_solvers.hpp"

namespace pitwall {

template class OcpQpSolver<3, 1, 8>;
template class OcpQpSolver<2, 3, 8>;
template class OcpQpSolver<1, 1, 8>;
template class OcpQpSolver<2, 1, 1>;
template class OcpQpSolver<2, 2, 1>;
template class OcpQpSolver<1, 1, 1>;

}  // namespace pitwall
