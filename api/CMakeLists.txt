# The job option table (api/job_option_table.hpp) with what it needs, a library of its own so
# that `pitwall submit` builds its flags from it without the storage and HTTP layers.
add_library(pitwall_job_options STATIC
  api_types.cpp
  problem.cpp
  json_body.cpp
  worker_bounds.cpp
  job_option_table.cpp
  sweep_options.cpp
  frontier_options.cpp
)
target_include_directories(pitwall_job_options PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_job_options PUBLIC pitwall_solver nlohmann_json::nlohmann_json)

# HTTP-independent request handling: validation, JSON shapes, problem+json, OpenAPI.
add_library(pitwall_api STATIC
  decimal_id.cpp
  last_event_id.cpp
  pagination.cpp
  resource_json.cpp
  service_context.cpp
  job_wakeups.cpp
  job_options.cpp
  job_progress_estimate.cpp
  track_handlers.cpp
  uploaded_file.cpp
  log_handlers.cpp
  track_summary.cpp
  vehicle_handlers.cpp
  job_handlers.cpp
  result_handlers.cpp
  sweep_table.cpp
  sweep_handlers.cpp
  system_handlers.cpp
  routes.cpp
  deployment_handlers.cpp
  regress_handlers.cpp
  sector_json.cpp
  comparison_json.cpp
  compare_handlers.cpp
  job_laps.cpp
  sector_choice.cpp
  lap_context.cpp
  lap_analysis_json.cpp
  analysis_handlers.cpp
  request_guard.cpp
  client_identity.cpp
  client_quotas.cpp
  event_stream_slots.cpp
  stored_track_summary.cpp
  unreadable_request.cpp
)
target_include_directories(pitwall_api PUBLIC ${CMAKE_SOURCE_DIR} ${PITWALL_GENERATED_DIR})
add_dependencies(pitwall_api pitwall_version)
target_link_libraries(pitwall_api PUBLIC pitwall_job_options pitwall_storage pitwall_solver
  nlohmann_json::nlohmann_json)
pitwall_precompile_headers(pitwall_api REUSE_FROM pitwall_solver)
