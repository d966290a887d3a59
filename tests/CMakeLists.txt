# One Catch2 executable per folder of tests/; every TEST_CASE is its own
# ctest entry (catch_discover_tests), so ctest -j runs them in parallel.
include(Catch)
add_library(demlab_test_main STATIC catch_main.cpp)
target_link_libraries(demlab_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(demlab_test_main PUBLIC
  DEMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DEMLAB_EXE="$<TARGET_FILE:demlab>")

foreach(part common reference dem studies cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp)
  if(sources)
    add_executable(test_${part} ${sources})
    target_include_directories(test_${part} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${part} PRIVATE demlab_test_main demlab_studies demlab_reference
                                               demlab_dem demlab_common demlab_warnings)
    add_dependencies(test_${part} demlab)
    # One precompiled header for all test executables (same flags).
    if(NOT DEFINED pch_from)
      set(pch_from test_${part})
      demlab_precompile(test_${part} <catch2/catch.hpp> <chrono> <filesystem> <fstream> <random>
                        <nlohmann/json.hpp>)
    else()
      demlab_precompile_reuse(test_${part} ${pch_from})
    endif()
    catch_discover_tests(test_${part} TEST_PREFIX "${part}: "
                         PROPERTIES TIMEOUT 300)
  endif()
endforeach()

# VTK output read back by the real VTK reader (python3-vtk9, tests only).
# The interpreter is the first python3 that imports vtk (Debian's module is
# in the system python, which a python3 earlier on PATH may not see); with
# none the script exits 77 and ctest reports the test as skipped.
add_executable(vtk_write_sample vtk/vtk_write_sample.cpp)
target_link_libraries(vtk_write_sample PRIVATE demlab_common demlab_warnings)
set(DEMLAB_VTK_PYTHON "")
foreach(candidate python3 /usr/bin/python3)
  find_program(found_${candidate} NAMES ${candidate} NAMES_PER_DIR)
  if(NOT DEMLAB_VTK_PYTHON AND found_${candidate})
    execute_process(COMMAND ${found_${candidate}} -c "import vtkmodules.vtkIOXML"
                    RESULT_VARIABLE vtk_missing OUTPUT_QUIET ERROR_QUIET)
    if(vtk_missing EQUAL 0)
      set(DEMLAB_VTK_PYTHON ${found_${candidate}})
    elseif(NOT DEMLAB_VTK_PYTHON_FALLBACK)
      set(DEMLAB_VTK_PYTHON_FALLBACK ${found_${candidate}})
    endif()
  endif()
endforeach()
if(NOT DEMLAB_VTK_PYTHON)
  set(DEMLAB_VTK_PYTHON ${DEMLAB_VTK_PYTHON_FALLBACK})
endif()
if(DEMLAB_VTK_PYTHON)
  add_test(NAME "common: VTK files read back by vtkXMLPolyDataReader"
           COMMAND ${DEMLAB_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vtk/read_back.py
                   $<TARGET_FILE:vtk_write_sample> ${CMAKE_CURRENT_BINARY_DIR}/vtk_read_back)
  set_tests_properties("common: VTK files read back by vtkXMLPolyDataReader"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
# Checkpoints: a run killed between two checkpoints and resumed gives the
# files of the run that was never stopped (standard library python only).
find_program(DEMLAB_PYTHON NAMES python3)
if(DEMLAB_PYTHON)
  foreach(method verlet abm4)
    add_test(NAME "cli: a ${method} many-body run killed and resumed gives the same files"
             COMMAND ${DEMLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_after_kill.py
                     $<TARGET_FILE:demlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/many/resume_gas.toml
                     ${CMAKE_CURRENT_BINARY_DIR}/resume_after_kill_${method} ${method})
    set_tests_properties("cli: a ${method} many-body run killed and resumed gives the same files"
                         PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  endforeach()
endif()
if(DEMLAB_VTK_PYTHON)
  add_test(NAME "cli: a many-body run's VTK frames read back by vtkXMLPolyDataReader"
           COMMAND ${DEMLAB_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vtk/read_many.py
                   $<TARGET_FILE:demlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/many/small_gas.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/vtk_read_many
                   ${PROJECT_SOURCE_DIR}/../shared/tools/check-output)
  set_tests_properties("cli: a many-body run's VTK frames read back by vtkXMLPolyDataReader"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  add_test(NAME "cli: a frictional many-body run's VTK frames carry angular velocities"
           COMMAND ${DEMLAB_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vtk/read_many.py
                   $<TARGET_FILE:demlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/many/small_gas_friction.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/vtk_read_many_friction
                   ${PROJECT_SOURCE_DIR}/../shared/tools/check-output)
  set_tests_properties("cli: a frictional many-body run's VTK frames carry angular velocities"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
