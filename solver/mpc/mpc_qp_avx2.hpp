#pragma once

// The two entry points of the AVX2 copy of the QP solver core (mpc_qp_avx2.cpp), the only
// symbols of that object left global (solver/mpc/CMakeLists.txt names their mangled forms).
// Call them only once qpKernelAvailable(QpKernel::Avx2) has checked the CPU.

#include <cstddef>
#include <memory>

#include "solver/mpc/mpc_qp.hpp"

namespace pitwall {

// kMpcQpLayout as that copy was compiled.
std::size_t mpcQpLayoutAvx2();
std::unique_ptr<MpcQpEngine> makeMpcQpEngineAvx2(int horizon, const OcpQpSettings& settings);

}  // namespace pitwall
