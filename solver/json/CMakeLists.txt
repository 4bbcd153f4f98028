# sources of solver/json: the depth bound every JSON document we read goes through
target_sources(pitwall_solver PRIVATE json_depth.cpp)
