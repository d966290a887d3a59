# pair_style demlab and fix nve/demlab for LAMMPS, and the driver
# demlab-lammps that registers them (docs/lammps.md). Added by the root
# CMakeLists.txt when DEMLAB_LAMMPS is on (Debian: liblammps-dev, with
# libopenmpi-dev).
add_library(demlab_lammps STATIC pair_demlab.cpp pair_demlab_table.cpp pair_law.cpp
                          table_contact.cpp fix_nve_demlab.cpp fix_table_demlab.cpp
                          fix_wall_demlab.cpp)
# compat/ first: Debian's LAMMPS headers need the fmt shim (compat/fmt/format.h).
target_include_directories(demlab_lammps BEFORE PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/compat)
target_link_libraries(demlab_lammps PUBLIC LAMMPS::lammps demlab_reference demlab_dem demlab_common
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
  # The table method (pair_coeff ... table FILE, fix table/demlab) against
  # `demlab run --method table`, both reading the tables of one cache
  # (built by the first of these tests to run: they share the lock).
  # Tolerances: about 30x the measured differences (docs/lammps.md: a
  # rounding difference grows where a state crosses between a table's grid
  # and its curve, which the force pairs do not have).
  set(tcache --method table --table-cache ${CMAKE_CURRENT_BINARY_DIR}/tables)
  set(ttests)
  foreach(np 1 2)
    set(t "lammps: table method, periodic gas of 50, demlab-lammps on ${np} rank(s) = demlab run --method table")
    add_test(NAME "${t}"
             COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} ${tcache} --np ${np}
                     --scene ${dir}/gas.toml --dt 2e-6 --box 0.012,0.012,0.012
                     --tol-x 1e-9 --tol-v 3e-6 --work ${CMAKE_CURRENT_BINARY_DIR}/table-gas-${np})
    list(APPEND ttests "${t}")
  endforeach()
  foreach(newton on off)
    set(t "lammps: table method, polydisperse bed on a floor (scaled tables, table wall), 2 ranks, newton ${newton} = demlab run --method table")
    set(off)
    if(newton STREQUAL "off")
      set(off --newton-off)
    endif()
    add_test(NAME "${t}"
             COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} ${tcache} --np 2 ${off}
                     --scene ${dir}/bed.toml --dt 2e-6 --box 0.01,0.01,0.02
                     --tol-x 3e-8 --tol-v 3e-5 --work ${CMAKE_CURRENT_BINARY_DIR}/table-bed-${newton})
    list(APPEND ttests "${t}")
  endforeach()
  set(t "lammps: table method, kuwabara-kono (each contact's impact speed kept across steps and ranks), 2 ranks = demlab run --method table")
  add_test(NAME "${t}"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} ${tcache} --np 2
                   --scene ${dir}/collide_kk.toml --dt 1e-6 --tol-x 1e-16 --tol-v 1e-13
                   --work ${CMAKE_CURRENT_BINARY_DIR}/table-kk)
  list(APPEND ttests "${t}")
  set(t "lammps: table method, kuwabara-kono gas of 125: 2 ranks (newton on, off) = 1 rank (the contacts' state crosses ranks and ghosts)")
  add_test(NAME "${t}"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/table_ranks.py ${exes} --tol 1e-11
                   --work ${CMAKE_CURRENT_BINARY_DIR}/table-ranks)
  set_tests_properties("${t}" PROPERTIES PROCESSORS 2)
  set_tests_properties(${ttests} PROPERTIES RESOURCE_LOCK lammps_tables)
  add_test(NAME "lammps: pair_coeff tsuji restitution 0.8 gives 0.8 in a head-on collision"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/restitution.py $<TARGET_FILE:demlab-lammps>
                   ${CMAKE_CURRENT_BINARY_DIR}/restitution)
  add_test(NAME "lammps: undamped, fix nve/demlab = fix nve/sphere byte for byte and = demlab run --method verlet"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/agreement.py ${exes} --np 1 --nve-sphere-identical
                   --scene ${dir}/collide_elastic.toml --dt 1e-6 --tol-x 1e-16 --tol-v 1e-13
                   --work ${CMAKE_CURRENT_BINARY_DIR}/collide-elastic)
  set_tests_properties("lammps: four spheres on a floor, demlab-lammps on 2 rank(s) = demlab run --method verlet; its dump scores as the run"
                       "lammps: periodic gas of 50, demlab-lammps on 2 rank(s) = demlab run --method verlet"
                       "lammps: table method, periodic gas of 50, demlab-lammps on 2 rank(s) = demlab run --method table"
                       "lammps: table method, polydisperse bed on a floor (scaled tables, table wall), 2 ranks, newton on = demlab run --method table"
                       "lammps: table method, polydisperse bed on a floor (scaled tables, table wall), 2 ranks, newton off = demlab run --method table"
                       "lammps: table method, kuwabara-kono (each contact's impact speed kept across steps and ranks), 2 ranks = demlab run --method table"
                       PROPERTIES PROCESSORS 2)
  execute_process(COMMAND ${DEMLAB_PYTHON3} ${dir}/bad_input.py --list
                  OUTPUT_VARIABLE cases OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  # the small tables of the table cases, built once (a fixture)
  add_test(NAME "lammps: bad input: the tables of the table cases"
           COMMAND ${DEMLAB_PYTHON3} ${dir}/bad_input.py --tables $<TARGET_FILE:demlab>
                   ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
  set_tests_properties("lammps: bad input: the tables of the table cases"
                       PROPERTIES FIXTURES_SETUP lammps_bad_tables)
  foreach(case IN LISTS cases)
    add_test(NAME "lammps: bad input: ${case}"
             COMMAND ${DEMLAB_PYTHON3} ${dir}/bad_input.py $<TARGET_FILE:demlab-lammps> ${case}
                     ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
    if(case MATCHES "^table:")
      set_tests_properties("lammps: bad input: ${case}" PROPERTIES FIXTURES_REQUIRED lammps_bad_tables)
    endif()
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dir}/bad_input.py)
endif()
