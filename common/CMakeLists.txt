# common/: scene, laws, closed forms, trajectories, scoring, writers.
file(GLOB DEMLAB_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(demlab_common STATIC ${DEMLAB_COMMON_SOURCES})
target_include_directories(demlab_common PUBLIC ${PROJECT_SOURCE_DIR}
                                                ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(demlab_common
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus demlab_warnings)
demlab_precompile(demlab_common)
