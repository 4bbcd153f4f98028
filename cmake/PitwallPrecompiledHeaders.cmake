# Precompiled third-party headers. Most translation units here include Eigen, nlohmann-json and
# (tests) GoogleTest. Their parsing is paid once per precompiled header instead of once per unit:
# 0.2-0.7 CPU-s less per unit of the solver at -O3 (lto_nlp, json_depth, track, corridor, with and
# without it, 2026-12-24), where a unit takes 2-4 CPU-s; the rest is instantiating and optimising
# templates, which a precompiled header does not save. A target's units share one precompiled
# header (CMake's target_precompile_headers), and targets with the same libraries and options
# share one between them (REUSE_FROM below), in the sanitizer build too.
# -DPITWALL_PCH=OFF builds without them, e.g. to check that every file includes what it uses.
option(PITWALL_PCH "Precompile the third-party headers the targets include" ON)

set(PITWALL_PCH_STD <algorithm> <chrono> <cmath> <cstdint> <functional> <map> <memory>
                    <optional> <sstream> <stdexcept> <string> <vector>)

# pitwall_precompile_headers(target [EIGEN] [JSON] [GTEST] [HTTPLIB]): the standard headers
# above plus the named libraries, which the target must have on its include path.
# pitwall_precompile_headers(target REUSE_FROM other): the target compiles with other's
# precompiled header instead of making its own (5-10 CPU-s each): for targets with the same
# libraries and compile options. GCC checks that the header fits (-Winvalid-pch, an error with
# -Werror), so a target whose options drift apart fails its build instead of silently parsing
# everything again: a macro defined where the header was made must be defined the same in the
# unit (car_unit_tests, without PITWALL_DATA_DIR, has its own), one defined only in the unit is
# fine where the headers do not use it (PITWALL_SOURCE_DIR of the service tests).
function(pitwall_precompile_headers target)
  if(NOT PITWALL_PCH)
    return()
  endif()
  cmake_parse_arguments(PCH "EIGEN;JSON;GTEST;HTTPLIB" "REUSE_FROM" "" ${ARGN})
  if(PCH_REUSE_FROM)
    target_precompile_headers(${target} REUSE_FROM ${PCH_REUSE_FROM})
    return()
  endif()
  set(headers ${PITWALL_PCH_STD})
  if(PCH_EIGEN)
    list(APPEND headers <Eigen/Core>)
  endif()
  if(PCH_JSON)
    list(APPEND headers <nlohmann/json.hpp>)
  endif()
  if(PCH_GTEST)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  if(PCH_HTTPLIB)
    list(APPEND headers <httplib.h>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()
