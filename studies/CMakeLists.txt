# studies/: the published studies, tradeoff, regress: drivers over
# reference/ and dem/.
file(GLOB DEMLAB_STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DEMLAB_STUDIES_SOURCES)
  add_library(demlab_studies STATIC ${DEMLAB_STUDIES_SOURCES})
else()
  add_library(demlab_studies INTERFACE)
endif()
target_link_libraries(demlab_studies INTERFACE demlab_reference demlab_dem)
if(DEMLAB_STUDIES_SOURCES)
  target_link_libraries(demlab_studies PUBLIC demlab_reference demlab_dem PRIVATE demlab_warnings)
  demlab_precompile(demlab_studies <chrono> <filesystem> <fstream> <nlohmann/json.hpp>)
endif()
