#pragma once

// The one implementation of MpcQpEngine, included by each compiled copy of the solver core
// (mpc_qp_kernel.cpp, mpc_qp_avx2.cpp): the same source, built for two instruction sets.

#include "solver/mpc/mpc_qp.hpp"
#include "solver/qp/ocp_qp_solver.hpp"

namespace pitwall::mpc_qp_detail {

template <QpKernel Kernel>
class MpcQpEngineOf final : public MpcQpEngine {
 public:
  MpcQpEngineOf(int horizon, const OcpQpSettings& settings) : solver_(horizon, settings) {}
  const OcpQpInfo& solve(const MpcQp& qp) override { return solver_.solve(qp); }
  void shiftSolution() override { solver_.shiftSolution(); }
  void setWarmPrimal(int k, const StateVector& x, const InputVector& u) override {
    solver_.setWarmPrimal(k, x, u);
  }
  const MpcQpSolution& solution() const override { return solver_.solution(); }
  const OcpQpSettings& settings() const override { return solver_.settings(); }
  void setSettings(const OcpQpSettings& settings) override { solver_.setSettings(settings); }
  QpKernel kernel() const override { return Kernel; }

 private:
  OcpQpSolver<kMpcQpNx, kMpcQpNu, kMpcQpNg, kMpcQpNbx> solver_;
};

}  // namespace pitwall::mpc_qp_detail
