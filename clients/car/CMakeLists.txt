# The car binary: MPC-Curv on a state stream. Links the solver core only (no HTTP, no SQLite).
add_library(pitwall_car STATIC
  state_message.cpp
  state_csv.cpp
  stale_guard.cpp
  command_message.cpp
  deadline_stats.cpp
  line_reader.cpp
  signal_flags.cpp
  car_options.cpp
  car_loop.cpp
  first_states.cpp
  line_command.cpp
  line_loader.cpp
  race_line_controller.cpp
  realtime.cpp
)
target_include_directories(pitwall_car PUBLIC ${CMAKE_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(pitwall_car PUBLIC pitwall_solver Threads::Threads)
pitwall_precompile_headers(pitwall_car REUSE_FROM pitwall_solver)

add_executable(mpc-curv main.cpp)
target_link_libraries(mpc-curv PRIVATE pitwall_car)
