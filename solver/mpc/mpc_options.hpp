#pragma once

#include "solver/qp/ocp_qp_settings.hpp"

namespace pitwall {

struct MpcOptions {
  int horizon = 40;                       // T steps (paper: 40 = 1 s)
  double dt = 0.025;                      // control period and discretisation step [s]
  bool terminal_speed_constraint = true;  // v_x,T <= V̄_x(s_T) from the LTO profile
  int sqp_iterations = 1;                 // real-time iteration: one QP per control step
  int cold_start_iterations = 8;          // SQP iterations on the first call / after reset()
  // Proximal weights on the change from the linearisation point: keep each real-time iteration
  // inside the region where the linearisation holds.
  double state_proximal_weight = 1e-2;
  double input_proximal_weight = 1e-3;
  // Soft constraints: L1 (exact) and L2 penalties per unit of violation.
  double track_slack_l1 = 1e3;     // per m
  double track_slack_l2 = 1e4;     // per m^2
  // Ellipse (normalised) and slip-angle (rad) rows. At 1e2 / 1e3 plans overdrew the ellipse by
  // 30-50% near the horizon's end; 1e3 / 1e4 was the best of the values tried (docs/mpc.md).
  double friction_slack_l1 = 1e3;
  double friction_slack_l2 = 1e4;
  double speed_slack_l1 = 10.0;  // terminal speed bound and v_x >= v_x,min, per m/s
  double speed_slack_l2 = 10.0;
  // Keep both axles' slip angles below the tyre's peak (see mpc_curv.cpp). Off by default: in
  // the FSG closed loop it made the car leave the track earlier (docs/mpc.md).
  bool slip_angle_constraint = false;
  // Projection of the measured position onto the reference path searches this far around the
  // predicted progress [m].
  double projection_window_m = 10.0;
  // After this many consecutive failed QPs the controller reports ok = false every step.
  int max_fallback_steps = 10;
  // The QP's own cap of 50 iterations cut plans off before convergence in the FSG closed loop;
  // 200 took the car from 45 m to 138 m before it left the track (docs/mpc.md).
  OcpQpSettings qp = [] {
    OcpQpSettings s;
    s.max_iterations = 200;
    return s;
  }();
};

}  // namespace pitwall
