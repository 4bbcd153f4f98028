#include <cstdlib>
#include <stdexcept>

#include "solver/mpc/mpc_qp.hpp"
#include "solver/mpc/mpc_qp_avx2.hpp"
#include "solver/mpc/mpc_qp_engine_of.hpp"

namespace pitwall {

std::string qpKernelName(QpKernel kernel) {
  switch (kernel) {
    case QpKernel::Auto:
      return "auto";
    case QpKernel::Generic:
      return "generic";
    case QpKernel::Avx2:
      return "avx2";
  }
  return "unknown";
}

QpKernel parseQpKernel(const std::string& name) {
  for (const QpKernel kernel : {QpKernel::Auto, QpKernel::Generic, QpKernel::Avx2}) {
    if (name == qpKernelName(kernel)) return kernel;
  }
  throw std::invalid_argument("unknown QP kernel '" + name + "': expected auto, generic or avx2");
}

bool qpKernelAvailable(QpKernel kernel) {
  switch (kernel) {
    case QpKernel::Auto:
    case QpKernel::Generic:
      return true;
    case QpKernel::Avx2:
#if PITWALL_QP_AVX2
      // Idempotent; needed should this ever run before libgcc's own constructor has.
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             mpcQpLayoutAvx2() == kMpcQpLayout;
#else
      return false;
#endif
  }
  return false;
}

QpKernel resolveQpKernel(QpKernel requested) {
  if (requested == QpKernel::Auto) {
    if (const char* forced = std::getenv("PITWALL_QP_KERNEL"); forced && *forced) {
      try {
        requested = parseQpKernel(forced);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("PITWALL_QP_KERNEL: ") + e.what());
      }
    }
  }
  if (requested == QpKernel::Auto) {
    return qpKernelAvailable(QpKernel::Avx2) ? QpKernel::Avx2 : QpKernel::Generic;
  }
  if (!qpKernelAvailable(requested)) {
    throw std::invalid_argument(
        "QP kernel '" + qpKernelName(requested) +
        "' is not available: this build has it only for x86-64 without PITWALL_TARGET_CPU, and "
        "it needs a CPU with AVX2 and FMA");
  }
  return requested;
}

std::unique_ptr<MpcQpEngine> makeMpcQpEngine(int horizon, const OcpQpSettings& settings,
                                             QpKernel kernel) {
#if PITWALL_QP_AVX2
  if (resolveQpKernel(kernel) == QpKernel::Avx2) return makeMpcQpEngineAvx2(horizon, settings);
#else
  resolveQpKernel(kernel);
#endif
  return std::make_unique<mpc_qp_detail::MpcQpEngineOf<QpKernel::Generic>>(horizon, settings);
}

}  // namespace pitwall
