# pair_style demlab and fix nve/demlab for LAMMPS, and the driver
# demlab-lammps that registers them (docs/lammps.md). Added by the root
# CMakeLists.txt when DEMLAB_LAMMPS is on (Debian: liblammps-dev, with
# libopenmpi-dev).
add_library(demlab_lammps STATIC pair_demlab.cpp pair_law.cpp fix_nve_demlab.cpp
                          fix_wall_demlab.cpp)
# compat/ first: Debian's LAMMPS headers need the fmt shim (compat/fmt/format.h).
target_include_directories(demlab_lammps BEFORE PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/compat)
target_link_libraries(demlab_lammps PUBLIC LAMMPS::lammps demlab_reference demlab_common
                      PRIVATE demlab_warnings)

add_executable(demlab-lammps demlab_lammps.cpp)
target_link_libraries(demlab-lammps PRIVATE demlab_lammps demlab_warnings)
set_target_properties(demlab-lammps PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
