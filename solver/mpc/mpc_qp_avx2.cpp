// The solver core compiled for AVX2 + FMA. solver/mpc/CMakeLists.txt gives this file -mavx2
// -mfma and EIGEN_MAX_ALIGN_BYTES=16, then links it into one object in which only the two
// functions below stay global. Nothing here may run before mpc_qp_kernel.cpp has checked the CPU.

#include <cstddef>
#include <memory>

#include "solver/mpc/mpc_qp_avx2.hpp"
#include "solver/mpc/mpc_qp_engine_of.hpp"

namespace pitwall {

std::size_t mpcQpLayoutAvx2() {
  return kMpcQpLayout;
}

std::unique_ptr<MpcQpEngine> makeMpcQpEngineAvx2(int horizon, const OcpQpSettings& settings) {
  return std::make_unique<mpc_qp_detail::MpcQpEngineOf<QpKernel::Avx2>>(horizon, settings);
}

}  // namespace pitwall
