cmake_minimum_required(VERSION 3.25)
project(pitwall VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PITWALL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PITWALL_WERROR "Treat warnings as errors" ON)
option(PITWALL_BUILD_TESTS "Build the tests and benchmarks under tests/ (the Docker image turns them off)" ON)
option(PITWALL_BUILD_BENCHMARKS "Build the benchmarks under tests/bench" ON)
option(PITWALL_FUZZ "Build only the libFuzzer harnesses of tests/fuzz (clang)" OFF)
include(cmake/PitwallPrecompiledHeaders.cmake)
# The CPU the binaries are for, passed as -march (e.g. x86-64-v3 for AVX2/FMA, native). Empty:
# the compiler's generic x86-64, which runs anywhere; MPC-Curv's QP solver core is then built a
# second time for AVX2 + FMA and picked at run time where the CPU has them (PITWALL_QP_AVX2,
# solver/mpc/mpc_qp.hpp), which is most of what a target CPU gains. With a target CPU set the
# whole binary uses its instructions and stops with SIGILL on a CPU without them.
set(PITWALL_TARGET_CPU "" CACHE STRING "CPU for -march (empty = the compiler's generic default)")
set(PITWALL_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared tracks and vehicles used by tests and benchmarks")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(PITWALL_TARGET_CPU)
  add_compile_options(-march=${PITWALL_TARGET_CPU})
endif()
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(PITWALL_WERROR)
  add_compile_options(-Werror)
endif()
if(PITWALL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# The Debian package is compiled with OpenSSL/zlib/brotli support: its CFLAGS must be used, or
# the class layouts in httplib.h disagree with the library.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

# pitwall_version.hpp: "0.1.0+<git describe>", stamped into every result so a race line says
# which build solved it.
set(PITWALL_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(pitwall_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${PITWALL_GENERATED_DIR}/pitwall_version.hpp -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${PITWALL_GENERATED_DIR}/pitwall_version.hpp
  COMMENT "Stamping the version")

if(PITWALL_FUZZ)
  # A fuzz build (tests/fuzz/run.sh): the parsers and their harnesses, nothing else.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PITWALL_FUZZ needs clang: CXX=clang++ cmake -DPITWALL_FUZZ=ON ...")
  endif()
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(solver)
add_subdirectory(storage)
add_subdirectory(api)
add_subdirectory(server)
add_subdirectory(clients)

if(PITWALL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
