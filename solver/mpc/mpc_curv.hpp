#pragma once

// MPC-Curv (paper §III-B): time-domain NMPC on the curvilinear model, RK4 with Delta t = 25 ms,
// progress s fixed from the previous solution, cost -Delta t s-dot + q_n n^2 + q_mu mu^2 + u'Ru +
// q_beta (beta_dyn - beta_kin)^2, soft track / friction-ellipse / terminal-speed constraints.
// Solved by real-time iterations: each control step linearises the model along the shifted
// previous solution (exact Jacobians through the model template) and solves one structured QP
// (solver/qp). Everything is sized in the constructor; control() allocates nothing.

#include <memory>
#include <vector>

#include "solver/model/model_state.hpp"
#include "solver/mpc/inputs_in_flight.hpp"
#include "solver/mpc/mpc_options.hpp"
#include "solver/mpc/mpc_qp.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/controller.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class MpcCurv : public Controller {
 public:
  static constexpr int kNx = kMpcQpNx;
  static constexpr int kNu = kMpcQpNu;
  static constexpr int kNg = kMpcQpNg;
  static constexpr int kNbx = kMpcQpNbx;
  using Qp = MpcQp;

  // The reference path must outlive the controller.
  MpcCurv(const VehicleParams& vehicle, const ReferencePath& reference, const MpcOptions& options);

  ControlOutput control(const CarState& state) override;
  void reset() override;

  // The curvilinear state of `state` on the reference path (the MPC's x_0).
  State toPathState(const CarState& state, double& s) const;

  // The last predicted trajectory (stages 0..T) and its progress values.
  const std::vector<State>& predictedStates() const { return x_bar_; }
  const std::vector<double>& predictedProgress() const { return s_bar_; }
  const MpcOptions& options() const { return options_; }
  // The last QP and its solution, for diagnostics (which soft row took the slack).
  const Qp& lastQp() const { return qp_; }
  const MpcQpSolution& lastQpSolution() const { return solver_->solution(); }
  // The compiled copy of the QP solver that runs (MpcOptions::qp_kernel): Generic or Avx2.
  QpKernel qpKernel() const { return solver_->kernel(); }

 private:
  void initialiseTrajectory(const State& x0);
  double steeringLag() const;  // the lag modelled in the delay compensation [s], 0 = none
  void buildQp(const State& x0);
  bool solveOnce(const State& x0, int& iterations);
  void shiftTrajectory();
  void restartPlan();  // forget the plan (after too many failed QPs), stay initialised
  void updateProgress(double s0);
  Input brakingInput(const State& x0) const;

  VehicleParams vehicle_;  // the vehicle with MpcOptions::grip_scale applied
  double speed_scale_;     // sqrt(grip_scale) on the terminal speed bound
  const ReferencePath& reference_;
  MpcOptions options_;
  Qp qp_;
  std::unique_ptr<MpcQpEngine> solver_;
  std::vector<State> x_bar_;   // linearisation trajectory, stages 0..T
  std::vector<Input> u_bar_;   // stages 0..T-1
  std::vector<double> s_bar_;  // fixed progress per stage (unwrapped)
  bool has_solution_ = false;
  bool restart_ = false;
  bool initialised_ = false;  // a plan was solved since construction / reset(): steps are capped //
                              // the last QP failed: re-initialise the plan
  int failed_steps_ = 0;
  double last_s_ = 0.0;
  InputsInFlight in_flight_;  // options.delay_steps of sent commands
  // With options.model_steering_lag: the angle the car's ECU has integrated from the rates sent
  // (the steering follows it with the lag), set from the measured angle after a reset.
  double commanded_steering_ = 0.0;
  bool has_commanded_steering_ = false;
};

}  // namespace pitwall
