file(GLOB DEMLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(demlab ${DEMLAB_CLI_SOURCES})
target_link_libraries(demlab PRIVATE demlab_studies demlab_reference demlab_dem demlab_common
                                     CLI11::CLI11 demlab_warnings)
demlab_precompile(demlab <chrono> <filesystem> <fstream> <fmt/format.h> <nlohmann/json.hpp>
                  <CLI/CLI.hpp>)
set_target_properties(demlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
