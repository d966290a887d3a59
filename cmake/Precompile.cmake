# Precompiled headers: the third-party and standard headers most of a
# target's files include (Eigen, nlohmann/json, CLI11, catch2 among them),
# parsed once per target instead of once per file; docs/robustness.md,
# "CI time (session 14)", has the measurement. DEMLAB_PCH=OFF builds
# without them (the fuzz preset does, so a file that forgets an include
# still fails somewhere in CI).
option(DEMLAB_PCH "Precompile the common third-party and standard headers" ON)

set(DEMLAB_PCH_BASE <algorithm> <array> <cmath> <cstdint> <functional> <limits> <map>
                    <memory> <optional> <set> <span> <sstream> <string> <variant> <vector>
                    <Eigen/Core> <fmt/core.h>)

# demlab_precompile(target [header ...]): the base set and the extra headers.
# Targets with the same flags and headers may share one precompiled header
# with demlab_precompile_reuse(target from).
function(demlab_precompile target)
  if(DEMLAB_PCH)
    target_precompile_headers(${target} PRIVATE ${DEMLAB_PCH_BASE} ${ARGN})
  endif()
endfunction()
function(demlab_precompile_reuse target from)
  if(DEMLAB_PCH)
    target_precompile_headers(${target} REUSE_FROM ${from})
  endif()
endfunction()
