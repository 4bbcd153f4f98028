add_executable(bench_lto bench_lto.cpp)
target_include_directories(bench_lto PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_lto PRIVATE pitwall_solver)
target_compile_definitions(bench_lto PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")

add_executable(bench_mpc bench_mpc.cpp)
target_include_directories(bench_mpc PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_mpc PRIVATE pitwall_solver)
target_compile_definitions(bench_mpc PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")

add_executable(bench_server_load bench_server_load.cpp)
target_link_libraries(bench_server_load PRIVATE
  pitwall_test_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
target_compile_definitions(bench_server_load PRIVATE
  PITWALL_DATA_DIR="${PITWALL_DATA_DIR}"
  PITWALL_SERVER_BINARY="$<TARGET_FILE:pitwall-server>")
add_dependencies(bench_server_load pitwall-server)

add_executable(bench_car_latency bench_car_latency.cpp)
target_include_directories(bench_car_latency PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_car_latency PRIVATE pitwall_solver nlohmann_json::nlohmann_json)
add_dependencies(bench_car_latency mpc-curv)

# The car binary's first reply from starts on and off the plans it prepares (docs/car.md).
add_executable(bench_first_reply bench_first_reply.cpp)
target_link_libraries(bench_first_reply PRIVATE pitwall_car nlohmann_json::nlohmann_json)

add_executable(bench_queue_claims bench_queue_claims.cpp)
target_link_libraries(bench_queue_claims PRIVATE pitwall_storage pitwall_test_postgres)

# Issue 28's reproductions against a server binary (docs/server.md has the figures).
add_executable(bench_hardening bench_hardening.cpp)
target_link_libraries(bench_hardening PRIVATE
  pitwall_test_server pitwall_test_postgres PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
target_compile_definitions(bench_hardening PRIVATE
  PITWALL_DATA_DIR="${PITWALL_DATA_DIR}"
  PITWALL_SERVER_BINARY="$<TARGET_FILE:pitwall-server>")
add_dependencies(bench_hardening pitwall-server)

add_executable(bench_ocp_qp bench_ocp_qp.cpp)
target_include_directories(bench_ocp_qp PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_ocp_qp PRIVATE pitwall_solver nlohmann_json::nlohmann_json)

add_executable(bench_lto_sensitivity bench_lto_sensitivity.cpp)
target_include_directories(bench_lto_sensitivity PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_lto_sensitivity PRIVATE pitwall_solver)
target_compile_definitions(bench_lto_sensitivity PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")

# A sweep's warm-started chains against cold solves of every point (docs/lto.md "Sweeps").
add_executable(bench_lto_sweep bench_lto_sweep.cpp)
target_include_directories(bench_lto_sweep PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_lto_sweep PRIVATE pitwall_solver)
target_compile_definitions(bench_lto_sweep PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")
