target_sources(pitwall_unit_tests PRIVATE
  allocation_counter.cpp
  ocp_qp_allocation_test.cpp
  ocp_qp_constraints_test.cpp
  ocp_qp_lqr_test.cpp
  ocp_qp_soft_test.cpp
  ocp_qp_test_solvers_mpc_size.cpp
  ocp_qp_test_solvers_small.cpp
  ocp_qp_warm_start_test.cpp
)
