# rfekit::modal — see DESIGN.md section 3 for what this module owns.
file(GLOB RFEKIT_MODAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rfekit_modal ${RFEKIT_MODAL_SOURCES})
add_library(rfekit::modal ALIAS rfekit_modal)
target_link_libraries(rfekit_modal PUBLIC rfekit::rfe Spectra::Spectra PRIVATE rfekit_options)
target_include_directories(rfekit_modal PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
