# reference/: the CVODE event-driven solver and the table builder.
file(GLOB DEMLAB_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(demlab_reference STATIC ${DEMLAB_REFERENCE_SOURCES})
target_link_libraries(demlab_reference
  PUBLIC demlab_common
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolfixedpoint_shared
          SUNDIALS::sunnonlinsolnewton_shared
          demlab_warnings)
demlab_precompile(demlab_reference)
