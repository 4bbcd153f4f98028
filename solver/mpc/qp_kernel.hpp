#pragma once

#include <string>

namespace pitwall {

// Which compiled copy of the solver core runs the QP.
enum class QpKernel {
  Auto,     // the best the CPU has (or PITWALL_QP_KERNEL from the environment)
  Generic,  // x86-64 baseline (SSE2), or whatever -march the build was given
  Avx2,     // AVX2 + FMA (x86-64-v3 class CPUs); only in x86-64 builds without PITWALL_TARGET_CPU
};

// "auto", "generic", "avx2".
std::string qpKernelName(QpKernel kernel);
// The inverse; throws std::invalid_argument naming the accepted values.
QpKernel parseQpKernel(const std::string& name);
// True if this build has the kernel and this CPU can run it.
bool qpKernelAvailable(QpKernel kernel);
// What Auto means here: PITWALL_QP_KERNEL if set (it must name an available kernel, or this
// throws std::invalid_argument saying why), else Avx2 if available, else Generic.
QpKernel resolveQpKernel(QpKernel requested);

}  // namespace pitwall
