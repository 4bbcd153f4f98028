#pragma once

// The instances of the QP solver that the tests use, compiled once each in
// ocp_qp_test_solvers_*.cpp instead of again in every test file that uses them: one instance costs
// 10-15 s of a core to compile, about three times that under ASan. A test that needs another size
// adds it to both lists.

#include "solver/qp/ocp_qp_solver.hpp"

namespace pitwall {

extern template class OcpQpSolver<7, 2, 8>;  // the MPC's size, every row a full state box
extern template class OcpQpSolver<3, 1, 8>;
extern template class OcpQpSolver<2, 3, 8>;
extern template class OcpQpSolver<1, 1, 8>;
extern template class OcpQpSolver<2, 1, 1>;
extern template class OcpQpSolver<2, 2, 1>;
extern template class OcpQpSolver<1, 1, 1>;

}  // namespace pitwall
