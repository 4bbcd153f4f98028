target_sources(pitwall_unit_tests PRIVATE
  mpc_bounded_work_test.cpp
  mpc_closed_loop_test.cpp
  mpc_curv_test.cpp
  mpc_first_reply_test.cpp
  mpc_grip_observer_test.cpp
  mpc_power_limit_test.cpp
  mpc_qp_kernel_test.cpp
  mpc_shift_tail_test.cpp
  mpc_split_step_test.cpp
  mpc_tracking_test.cpp
)
if(PITWALL_QP_AVX2)
  foreach(binary pitwall mpc-curv pitwall-server)
    add_test(NAME mpc.avx2_copy_isolated_in_${binary}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_avx2_isolation.sh $<TARGET_FILE:${binary}>)
  endforeach()
endif()

pitwall_default_test_timeout(120)
