# sources of solver/track: import of track files, cone-map reconstruction, smoothing, Track
target_sources(pitwall_solver PRIVATE
  centerline_csv.cpp
  centerline_validation.cpp
  closed_polyline.cpp
  cone_centerline.cpp
  cone_csv.cpp
  cone_loop.cpp
  cone_yaml.cpp
  delimited_text.cpp
  json_track.cpp
  loop_crossing.cpp
  segment_grid.cpp
  periodic_smoother.cpp
  periodic_quintic_spline.cpp
  periodic_spline.cpp
  track.cpp
  track_error.cpp
  track_fit.cpp
  track_limits.cpp
  track_source.cpp
)
