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

# Agreement with demlab's own runs and the bad-input cases
# (tests/lammps/, docs/lammps.md); python3 is a test dependency already.
if(BUILD_TESTING)
  find_program(DEMLAB_PYTHON3 NAMES python3 REQUIRED)
  set(dir ${PROJECT_SOURCE_DIR}/tests/lammps)
  set(exes --demlab $<TARGET_FILE:demlab> --lammps $<TARGET_FILE:demlab-lammps>
           --mpirun ${MPIEXEC_EXECUTABLE})
  foreach(np 1 2)
    # Tolerances: about 30x the measured differences (docs/lammps.md), far
    # below what a different scheme gives (fix nve/sphere's force velocity:
    # 8e-7 m on the four spheres).
    add_test(NAME "lammps: four spheres on a floor, demlab-lammps on ${np} rank(s) = demlab run --method verlet; its dump scores as the run"
             COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} --np ${np}
                     --scene ${dir}/collide.toml --dt 1e-6 --reference
                     --tol-x 1e-16 --tol-v 1e-13 --work ${CMAKE_CURRENT_BINARY_DIR}/collide-${np})
    add_test(NAME "lammps: periodic gas of 50, demlab-lammps on ${np} rank(s) = demlab run --method verlet"
             COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} --np ${np}
                     --scene ${dir}/gas.toml --dt 2e-6 --box 0.012,0.012,0.012
                     --tol-x 1e-12 --tol-v 1e-9 --work ${CMAKE_CURRENT_BINARY_DIR}/gas-${np})
  endforeach()
  add_test(NAME "lammps: every law (general, power, tsuji end force, linear end force, kuwabara-kono), 2 ranks = demlab run --method verlet"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} --np 2
                   --scene ${dir}/laws.toml --dt 1e-6 --tol-x 1e-16 --tol-v 1e-13
                   --work ${CMAKE_CURRENT_BINARY_DIR}/laws)
  set_tests_properties("lammps: every law (general, power, tsuji end force, linear end force, kuwabara-kono), 2 ranks = demlab run --method verlet"
                       PROPERTIES PROCESSORS 2)
  add_test(NAME "lammps: one sphere bouncing on a floor (data/scenes/peer_hertz_bounce.toml) = demlab run --method verlet"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} --np 1
                   --scene ${PROJECT_SOURCE_DIR}/data/scenes/peer_hertz_bounce.toml --dt 2e-6
                   --tol-x 1e-16 --tol-v 1e-13 --work ${CMAKE_CURRENT_BINARY_DIR}/bounce)
  add_test(NAME "lammps: pair_coeff tsuji restitution 0.8 gives 0.8 in a head-on collision"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/restitution.py $<TARGET_FILE:demlab-lammps>
                   ${CMAKE_CURRENT_BINARY_DIR}/restitution)
  add_test(NAME "lammps: undamped, fix nve/demlab = fix nve/sphere byte for byte and = demlab run --method verlet"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} --np 1 --nve-sphere-identical
                   --scene ${dir}/collide_elastic.toml --dt 1e-6 --tol-x 1e-16 --tol-v 1e-13
                   --work ${CMAKE_CURRENT_BINARY_DIR}/collide-elastic)
  set_tests_properties("lammps: four spheres on a floor, demlab-lammps on 2 rank(s) = demlab run --method verlet; its dump scores as the run"
                       "lammps: periodic gas of 50, demlab-lammps on 2 rank(s) = demlab run --method verlet"
                       PROPERTIES PROCESSORS 2)
  execute_process(COMMAND ${DEMLAB_PYTHON3} ${dir}/bad_input.py --list
                  OUTPUT_VARIABLE cases OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  foreach(case IN LISTS cases)
    add_test(NAME "lammps: bad input: ${case}"
             COMMAND ${DEMLAB_PYTHON3} ${dir}/bad_input.py $<TARGET_FILE:demlab-lammps> ${case}
                     ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dir}/bad_input.py)
endif()
