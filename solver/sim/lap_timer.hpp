#pragma once

#include <optional>

namespace pitwall {

// Lap counting on the unwrapped progress s: a lap ends each time s passes the next multiple of
// the track length going forward. A run that starts at the line (within `start_tolerance` of
// s = 0, e.g. from rest) times its first lap from t = 0; a run that starts elsewhere first
// drives to the line and times laps from that crossing (the out-lap is not a lap).
class LapTimer {
 public:
  LapTimer(double track_length, double start_s, double start_time, double start_tolerance = 1.0);

  // One integration step from (t0, s0) to (t1, s1). Returns the lap time when a timed lap ended
  // in it; the crossing time is interpolated linearly within the step.
  std::optional<double> update(double t0, double s0, double t1, double s1);

  int lapsCompleted() const { return laps_; }
  bool timing() const { return timing_; }
  // While timing: when the lap under way began, and the unwrapped s of the line it began at.
  double lapStartTime() const { return lap_start_time_; }
  double lapStartS() const { return next_line_ - length_; }

 private:
  double length_;
  double next_line_;  // unwrapped s of the next start-line crossing
  double lap_start_time_;
  bool timing_;
  int laps_ = 0;
};

}  // namespace pitwall
