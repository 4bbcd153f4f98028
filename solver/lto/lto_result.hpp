#pragma once

#include <string>
#include <vector>

namespace pitwall {

enum class LtoStatus {
  Solved,          // Ipopt converged (to tol, or to its acceptable level); all checks passed
  Infeasible,      // Ipopt found the problem (locally) infeasible: track too tight for the car
  IterationLimit,  // max_iterations reached
  TimeLimit,       // max_cpu_time reached
  Cancelled,       // the progress callback asked to stop
  Failed,          // any other Ipopt failure, or a result that failed our checks
};

const char* toString(LtoStatus status);

// One node of the race line. s, n, mu refer to the track's centre line (the LTO's reference
// path); x, y, psi, kappa describe the driven line itself.
struct RaceLinePoint {
  double s = 0.0;              // centre-line arc length of the node [m]
  double n = 0.0;              // lateral offset, positive left [m]
  double mu = 0.0;             // heading relative to the centre line [rad]
  double vx = 0.0;             // [m/s]
  double vy = 0.0;             // [m/s]
  double r = 0.0;              // yaw rate [rad/s]
  double delta = 0.0;          // steering angle [rad]
  double T = 0.0;              // driver command [-]
  double steer_rate = 0.0;     // d delta/dt [rad/s]
  double throttle_rate = 0.0;  // dT/dt [1/s]
  double time = 0.0;           // time since the start line [s]
  double x = 0.0;              // position [m]
  double y = 0.0;
  double psi = 0.0;     // heading of the driven line, atan2 convention (0 = +x) [rad]
  double kappa = 0.0;   // curvature of the driven line [1/m]
  double s_line = 0.0;  // arc length along the driven line [m]
  double ax = 0.0;      // body-frame accelerations [m/s^2]
  double ay = 0.0;
};

struct LtoResult {
  LtoStatus status = LtoStatus::Failed;
  std::string message;       // why, in words, when not solved
  std::string ipopt_status;  // Ipopt's own return code name
  double lap_time_s = 0.0;
  double objective = 0.0;
  int iterations = 0;
  double solve_time_s = 0.0;  // wall time of the Ipopt solve
  int nodes = 0;              // the paper's N (N + 1 points)
  double track_length_m = 0.0;
  double ds_m = 0.0;
  double max_track_violation_m = 0.0;
  double max_friction_violation = 0.0;  // max over nodes of (ellipse value - 1), >= 0
  double max_periodicity_error = 0.0;   // max |x_0 - f_s^d(x_N, u_N)| over the state
  double max_defect = 0.0;              // max dynamics defect over all nodes
  std::vector<RaceLinePoint> points;

  bool solved() const { return status == LtoStatus::Solved; }
};

}  // namespace pitwall
