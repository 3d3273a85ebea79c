# rfekit::crane — see DESIGN.md section 3 for what this module owns.
file(GLOB RFEKIT_CRANE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rfekit_crane ${RFEKIT_CRANE_SOURCES})
add_library(rfekit::crane ALIAS rfekit_crane)
target_link_libraries(rfekit_crane PUBLIC rfekit::modal PRIVATE rfekit_options)
target_include_directories(rfekit_crane PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
