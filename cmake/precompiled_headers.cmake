# Precompiled headers for a build without a compiler cache (CI's clean `make test`): every pipeline
# and test source parses the same large headers (Eigen, HDF5's C++ API, toml++, fmt, GoogleTest),
# and parsing them once per target instead of once per source is most of a clean build's saving.
# With a compiler launcher (ccache) they stay off by default: ccache cannot cache a source compiled
# with a precompiled header unless its sloppiness allows it, so every edit would recompile it all.
# The precompiled header only adds includes in front of each source; a source that forgets one of
# its own includes still fails in the default (launcher) build, which has none.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(gnssguard_pch_default OFF)
else()
  set(gnssguard_pch_default ON)
endif()
option(GNSSGUARD_PCH "Precompile the large library headers (default: on without a compiler launcher)"
       ${gnssguard_pch_default})

# What most pipeline sources include, directly or through core/manifest.hpp, io/hdf5_*.hpp and the
# Eigen-typed schema headers.
set(gnssguard_pch_library_headers
  <algorithm> <cmath> <cstdint> <filesystem> <optional> <string> <string_view> <vector>
  <Eigen/Core> <H5Cpp.h> <fmt/format.h> <toml++/toml.h>)
# The tests add GoogleTest and gmock.
set(gnssguard_pch_test_headers ${gnssguard_pch_library_headers} <gtest/gtest.h> <gmock/gmock.h>)

# Gives `target` its own precompiled header of the library headers.
function(gnssguard_precompile_library_headers target)
  if(GNSSGUARD_PCH)
    target_precompile_headers(${target} PRIVATE ${gnssguard_pch_library_headers})
  endif()
endfunction()
