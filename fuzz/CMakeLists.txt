# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz
# (the preset builds the target `fuzzers`: these executables and what they
# link, nothing else). Each fuzz_<name>.cpp reads its seeds from
# fuzz/corpus/<name>/ (scripts/fuzz).
file(GLOB DEMLAB_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(fuzzers)
foreach(src ${DEMLAB_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE demlab_common demlab_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${name})
endforeach()
