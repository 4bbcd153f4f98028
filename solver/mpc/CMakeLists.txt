target_sources(pitwall_solver PRIVATE closed_loop.cpp grip_observer.cpp inputs_in_flight.cpp
                                      mpc_curv.cpp mpc_qp_kernel.cpp)

# The QP solver core a second time, for AVX2 + FMA, chosen at run time (mpc_qp.hpp). Only for
# a generic x86-64 build: with PITWALL_TARGET_CPU the whole build already has the CPU's
# instructions.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND NOT PITWALL_TARGET_CPU)
  set(_default_avx2 ON)
else()
  set(_default_avx2 OFF)
endif()
option(PITWALL_QP_AVX2 "Also build MPC-Curv's QP solver for AVX2+FMA, picked at run time"
       ${_default_avx2})

if(PITWALL_QP_AVX2)
  add_library(pitwall_mpc_qp_avx2 OBJECT mpc_qp_avx2.cpp)
  target_include_directories(pitwall_mpc_qp_avx2 PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(pitwall_mpc_qp_avx2 PRIVATE Eigen3::Eigen)
  # 16-byte alignment as in the generic copy, so both agree on the layout of the QP data that
  # crosses between them (kMpcQpLayout checks it at run time).
  target_compile_definitions(pitwall_mpc_qp_avx2 PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
  target_compile_options(pitwall_mpc_qp_avx2 PRIVATE -mavx2 -mfma)

  # Every template instance in that object (Eigen's kernels, OcpQpSolver<...>::solve, the
  # std::vector members) has the same name as its generic twin. Left weak, the linker would
  # keep one of each, and generic code could end up calling AVX2 instructions (SIGILL on an
  # older CPU). So: link it into one relocatable object with its COMDAT groups resolved, then
  # make every symbol local except the two entry points. tests/unit/mpc checks the result.
  # GNU ld by name: with clang CMAKE_LINKER is ld.lld, which has no --force-group-allocation.
  find_program(PITWALL_GNU_LD NAMES ld.bfd REQUIRED)
  set(_isolated ${CMAKE_CURRENT_BINARY_DIR}/mpc_qp_avx2_isolated.o)
  add_custom_command(
    OUTPUT ${_isolated}
    COMMAND ${PITWALL_GNU_LD} -r --force-group-allocation -o ${_isolated}.tmp
            $<TARGET_OBJECTS:pitwall_mpc_qp_avx2>
    COMMAND ${CMAKE_OBJCOPY} --keep-global-symbol=_ZN7pitwall15mpcQpLayoutAvx2Ev
            --keep-global-symbol=_ZN7pitwall19makeMpcQpEngineAvx2EiRKNS_13OcpQpSettingsE
            ${_isolated}.tmp ${_isolated}
    COMMAND ${CMAKE_COMMAND} -E remove ${_isolated}.tmp
    DEPENDS pitwall_mpc_qp_avx2 $<TARGET_OBJECTS:pitwall_mpc_qp_avx2>
    COMMENT "Isolating the AVX2 copy of the QP solver core"
    COMMAND_EXPAND_LISTS VERBATIM)
  add_custom_target(pitwall_mpc_qp_avx2_isolated DEPENDS ${_isolated})
  target_sources(pitwall_solver PRIVATE ${_isolated})
  set_source_files_properties(${_isolated} TARGET_DIRECTORY pitwall_solver
                              PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
  add_dependencies(pitwall_solver pitwall_mpc_qp_avx2_isolated)
  set_source_files_properties(mpc_qp_kernel.cpp TARGET_DIRECTORY pitwall_solver
                              PROPERTIES COMPILE_DEFINITIONS PITWALL_QP_AVX2=1)
endif()
