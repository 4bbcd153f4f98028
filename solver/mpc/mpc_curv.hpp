#pragma once

// MPC-Curv (paper §III-B): time-domain NMPC on the curvilinear model, RK4 with Delta t = 25 ms,
// progress s fixed from the previous solution, cost -Delta t s-dot + q_n n^2 + q_mu mu^2 + u'Ru +
// q_beta (beta_dyn - beta_kin)^2, soft track / friction-ellipse / terminal-speed constraints.
// Solved by real-time iterations: each control step linearises the model along the shifted
// previous solution (exact Jacobians through the model template) and solves one structured QP
// (solver/qp). Everything is sized in the constructor; control() allocates nothing.

#include <memory>
#include <vector>

#include "solver/model/jet.hpp"
#include "solver/model/low_speed_branch.hpp"
#include "solver/model/model_state.hpp"
#include "solver/mpc/grip_observer.hpp"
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
  // Builds the first plan for `expected` now (uncapped, at start-up): when the first state comes
  // close to it (docs/mpc.md, "The first reply"), that reply is a warm, capped step.
  void prepare(const CarState& expected) override;
  // The same for several places the car may be when it sends its first state (on the grid, on
  // the line, rolling): the first state takes the prepared plan nearest to it, moved to it, if
  // one is near enough; any other first state starts cold within the recovery cap.
  void prepare(const std::vector<CarState>& expected);

  // Takes over the commands `previous` has sent (its actuator targets and the steps in flight)
  // for a controller that replaces it between two periods (the car loading a new race line):
  // its first step continues from what the actuators were told rather than from a reset.
  void continueCommandsOf(const MpcCurv& previous);

  // How the last control step's plan began.
  enum class PlanStart {
    Continued,  // the previous step's plan, shifted (every step of a run but the first)
    Prepared,   // a plan prepare() built, moved to the first state
    Cold,       // a rollout (no plan, or a restart after failed QPs)
    Recovered,  // the shifted plan after a failed QP, its QP started cold
  };
  PlanStart lastPlanStart() const { return last_start_; }
  // The plans the last prepare() built (one per expected state whose plan solved).
  int preparedPlans() const { return static_cast<int>(prepared_plans_.size()); }

  // The back-off from the edges it plans with: MpcOptions::track_margin_m, else the vehicle's
  // edge margin (the corridor its race line was planned in).
  double trackMargin() const { return track_margin_; }

  // The curvilinear state of `state` on the reference path (the MPC's x_0).
  State toPathState(const CarState& state, double& s) const;

  // The last predicted trajectory (stages 0..T) and its progress values.
  const std::vector<State>& predictedStates() const { return x_bar_; }
  const std::vector<double>& predictedProgress() const { return s_bar_; }
  const MpcOptions& options() const { return options_; }
  // The last QP and its solution, for diagnostics (which soft row took the slack).
  const Qp& lastQp() const { return qp_; }
  // The progress of each stage that QP was built at (predictedProgress() has moved on since).
  const std::vector<double>& lastQpProgress() const { return qp_progress_; }
  const MpcQpSolution& lastQpSolution() const { return solver_->solution(); }
  // The compiled copy of the QP solver that runs (MpcOptions::qp_kernel): Generic or Avx2.
  QpKernel qpKernel() const { return solver_->kernel(); }
  // The QP solver's settings as they stand (qpSettingsOf the options, with the warm start and
  // the iteration cap of the last solve).
  const OcpQpSettings& qpSettings() const { return solver_->settings(); }
  // The grip it plans with, relative to the vehicle file's (MpcOptions::grip_scale times what
  // the grip observer believes), and the observer (nullptr when MpcOptions::grip_observer is off).
  double plannedGripScale() const { return options_.grip_scale * believed_grip_; }
  const GripObserver* gripObserver() const { return grip_observer_.get(); }

 private:
  // The commands the controller has sent, integrated: what the car's actuators are heading to.
  struct Commanded {
    double delta = 0.0;
    double T = 0.0;
  };
  struct StepResult {
    Input u;
    bool ok = false;
    int iterations = 0;
    double max_slack = 0.0;
  };

  // The speed a plan heads for at progress s: the terminal speed bound, min(v_x,max,
  // (1 - terminal_speed_margin) sqrt(grip_scale) V̄_x(s)).
  double speedTarget(double s) const;
  // What a plausible driver does from x at progress s: steer towards the path's kinematic angle
  // and drive towards speedTarget(s) with half the grip, each at most at its rate limit.
  Input driverInput(const State& x, double s) const;
  // The rollout of driverInput from x0: the first plan, and the plan after a restart.
  void initialiseTrajectory(const State& x0);
  double steeringLag() const;  // the lag modelled in the delay compensation [s], 0 = none
  // The plan's start: the measured state rolled through the commands in flight, with the
  // controller's own commanded angle and driver command.
  State planStart(const State& measured, double& s0) const;
  // One control step's SQP work from x0 (at progress s0); `bounded`: within the per-step cap.
  StepResult plan(const State& x0, double s0, bool bounded);
  void buildQp(const State& x0);
  void addStageCost(int k, const ModelState<Jet<kNx>>& xj, double kappa);
  void addStateBoxes(int k, double s);
  void addTrackRows(int k, const ModelState<Jet<kNx>>& xj, double s);
  void addFrictionRows(int k, const ModelState<Jet<kNx>>& xj);
  // The car model's rows: each axle's wheel with the least grip to spare (at the linearisation
  // point), linearised in the state and the stage's input (the lags make the forces depend on it).
  // The plan's state and input at stage k as variables of a Jet over [x, u] (the terminal
  // stage's input: constants 0), and their values.
  struct StagePoint {
    ModelState<Jet<kNx + kNu>> x;
    ModelInput<Jet<kNx + kNu>> u;
    Eigen::Matrix<double, kNx + kNu, 1> z;
  };
  StagePoint stagePoint(int k) const;
  void addCarFrictionRows(int k);
  // |T| within which the motor's share alone stays on the friction ellipse at stage k.
  double throttleLimit(int k) const;
  void addDynamics(int k, double kappa);
  // Plans from now on with `belief` times the grip MpcOptions::grip_scale gives.
  void believeGrip(double belief);
  bool solveOnce(const State& x0, int& iterations);
  // The previous plan one step on; its new last stage per MpcOptions::tail.
  void shiftTrajectory();
  void restartPlan();  // forget the plan (after too many failed QPs), stay initialised
  void updateProgress(double s0);
  Input brakingInput(const State& x0) const;
  // A plan prepare() built, aside until the first state: the trajectory and the QP engine that
  // holds its solution (the warm start).
  struct PreparedPlan {
    State x0;
    double s0 = 0.0;
    std::vector<State> x;
    std::vector<Input> u;
    std::unique_ptr<MpcQpEngine> engine;
  };
  // The prepared plan for the first state x0 at s0, moved to it, in x_bar_ and solver_; false
  // (and nothing changed) when none is near enough.
  bool adoptPreparedPlan(const State& x0, double s0);

  VehicleParams vehicle_;  // the vehicle with MpcOptions::grip_scale and model applied
  // The same without the actuators' lags: the delay compensation rolls the steering's lag itself.
  VehicleParams rollout_vehicle_;
  // Both tyres' D at MpcOptions::grip_scale: what believeGrip scales.
  double grip_front_D_, grip_rear_D_;
  double believed_grip_ = 1.0;  // the grip observer's belief in use
  std::unique_ptr<GripObserver> grip_observer_;
  double speed_scale_;    // sqrt(planned grip scale) on the terminal speed bound
  double braking_reach_;  // [m/s^2] the most a braking zone's bound asks for
  double track_margin_;  // [m]
  LowSpeedBranch low_speed_;
  const ReferencePath& reference_;
  MpcOptions options_;
  Qp qp_;
  std::unique_ptr<MpcQpEngine> solver_;
  std::vector<State> x_bar_;   // linearisation trajectory, stages 0..T
  std::vector<Input> u_bar_;   // stages 0..T-1
  std::vector<double> s_bar_;  // fixed progress per stage (unwrapped)
  std::vector<double> qp_progress_;  // s_bar_ when the last QP was built
  bool has_solution_ = false;
  bool restart_ = false;  // the last QP failed: re-initialise the plan
  // The plan in x_bar_ was made by prepare() for the coming state: use it unshifted.
  bool prepared_ = false;
  std::vector<PreparedPlan> prepared_plans_;
  bool prepared_pending_ = false;  // the first state has yet to come
  bool prepared_moved_ = false;    // the plan in x_bar_ was moved to the state from another
  PlanStart last_start_ = PlanStart::Cold;
  // SQP iterations of the last cold start that its budget had no room for: done in the next
  // steps, within their budgets.
  int cold_sqp_left_ = 0;
  int failed_steps_ = 0;
  double last_s_ = 0.0;
  InputsInFlight in_flight_;  // options.delay_steps of sent commands
  // The steering angle and driver command integrated from the rates sent, the targets of the
  // car's actuators (ControlOutput::delta_target, T_target); set from the measured ones after a
  // reset. The plan starts from them: its rates integrate on them.
  Commanded commanded_;
  bool has_commanded_ = false;
};

}  // namespace pitwall
