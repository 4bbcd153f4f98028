#pragma once

// MPC-Curv's QP and the engine that solves it. The interior-point solve is most of a control
// step, and Eigen's fixed-size kernels run it ~20% faster with AVX2 and FMA than with the SSE2
// that a generic x86-64 binary may assume (docs/mpc.md). So the solver core is compiled twice,
// once for each, and the engine picks the best one the CPU has when it is made: one binary runs
// on any x86-64 and at full speed on the car's. The AVX2 copy is linked as one object whose
// symbols are all local except its factory (solver/mpc/CMakeLists.txt), so none of its template
// instances can stand in for the generic ones.

#include <cstddef>
#include <memory>

#include "solver/model/model_state.hpp"
#include "solver/mpc/qp_kernel.hpp"
#include "solver/qp/ocp_qp.hpp"
#include "solver/qp/ocp_qp_info.hpp"
#include "solver/qp/ocp_qp_settings.hpp"
#include "solver/qp/ocp_qp_solution.hpp"

namespace pitwall {

inline constexpr int kMpcQpNx = State::kSize;
inline constexpr int kMpcQpNu = Input::kSize;
inline constexpr int kMpcQpNg = 8;
inline constexpr int kMpcQpNbx = 3;  // steering, throttle, v_x
using MpcQp = OcpQp<kMpcQpNx, kMpcQpNu, kMpcQpNg, kMpcQpNbx>;
using MpcQpStage = OcpQpStage<kMpcQpNx, kMpcQpNu, kMpcQpNg, kMpcQpNbx>;
using MpcQpSolution = OcpQpSolution<kMpcQpNx, kMpcQpNu, kMpcQpNg, kMpcQpNbx>;
using MpcQpStageSolution = OcpQpStageSolution<kMpcQpNx, kMpcQpNu, kMpcQpNg, kMpcQpNbx>;

// Sizes and alignments of everything both copies of the solver core read or write. Eigen aligns
// fixed-size members to the vector width it compiles for, so the AVX2 copy is built with
// EIGEN_MAX_ALIGN_BYTES=16; if the two copies ever disagree, the AVX2 one is not used.
inline constexpr std::size_t kMpcQpLayout =
    sizeof(MpcQp) ^ (alignof(MpcQp) << 8) ^ (sizeof(MpcQpStage) << 12) ^
    (alignof(MpcQpStage) << 26) ^ (sizeof(MpcQpStageSolution) << 32) ^
    (alignof(MpcQpStageSolution) << 44) ^ (sizeof(OcpQpSettings) << 50) ^ (sizeof(OcpQpInfo) << 57);

// The QP solver behind an interface, so the copy compiled for the CPU can be chosen at run time.
// Made once per controller; solve() allocates nothing.
class MpcQpEngine {
 public:
  virtual ~MpcQpEngine() = default;
  virtual const OcpQpInfo& solve(const MpcQp& qp) = 0;
  virtual void shiftSolution() = 0;
  // The stored primal of stage k, the point the next warm-started solve starts from.
  virtual void setWarmPrimal(int k, const StateVector& x, const InputVector& u) = 0;
  virtual const MpcQpSolution& solution() const = 0;
  virtual const OcpQpSettings& settings() const = 0;
  virtual void setSettings(const OcpQpSettings& settings) = 0;
  virtual QpKernel kernel() const = 0;  // Generic or Avx2, never Auto
};

// Throws std::invalid_argument if `kernel` is not available (qpKernelAvailable).
std::unique_ptr<MpcQpEngine> makeMpcQpEngine(int horizon, const OcpQpSettings& settings,
                                             QpKernel kernel = QpKernel::Auto);

}  // namespace pitwall
