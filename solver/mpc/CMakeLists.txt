target_sources(pitwall_solver PRIVATE closed_loop.cpp inputs_in_flight.cpp mpc_curv.cpp)
