# The solver core: track, vehicle, model, LTO. No HTTP, no SQL.
add_library(pitwall_solver STATIC)
target_include_directories(pitwall_solver PUBLIC ${CMAKE_SOURCE_DIR})
# Eigen and Ipopt headers are third-party: include them as system headers so their warnings
# do not trip -Werror in our code.
target_link_libraries(pitwall_solver PUBLIC Eigen3::Eigen PkgConfig::IPOPT nlohmann_json::nlohmann_json
                                      PRIVATE yaml-cpp)
get_target_property(_ipopt_inc PkgConfig::IPOPT INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(pitwall_solver SYSTEM PUBLIC ${_ipopt_inc})
pitwall_precompile_headers(pitwall_solver EIGEN JSON)

add_subdirectory(json)
add_subdirectory(track)
add_subdirectory(vehicle)
add_subdirectory(model)
add_subdirectory(kkt)
add_subdirectory(lto)
add_subdirectory(qp)
add_subdirectory(raceline)
add_subdirectory(sim)
add_subdirectory(mpc)
add_subdirectory(analysis)
add_subdirectory(identify)
