# Precompiled third-party headers. Most translation units here include Eigen, nlohmann-json and
# (tests) GoogleTest, whose parsing alone costs about 2.5 s of a core per unit at -O3: more than
# the unit's own code in most of them, and paid again in the sanitizer build. A target's units get
# these headers precompiled once per target (CMake's target_precompile_headers).
# -DPITWALL_PCH=OFF builds without them, e.g. to check that every file includes what it uses.
option(PITWALL_PCH "Precompile the third-party headers the targets include" ON)

set(PITWALL_PCH_STD <algorithm> <chrono> <cmath> <cstdint> <functional> <map> <memory>
                    <optional> <sstream> <stdexcept> <string> <vector>)

# pitwall_precompile_headers(target [EIGEN] [JSON] [GTEST] [HTTPLIB]): the standard headers
# above plus the named libraries, which the target must have on its include path.
function(pitwall_precompile_headers target)
  if(NOT PITWALL_PCH)
    return()
  endif()
  cmake_parse_arguments(PCH "EIGEN;JSON;GTEST;HTTPLIB" "" "" ${ARGN})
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
