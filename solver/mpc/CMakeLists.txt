target_sources(pitwall_solver PRIVATE mpc_curv.cpp closed_loop.cpp)
