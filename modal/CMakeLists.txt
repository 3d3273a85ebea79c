# rfekit::modal — docs/architecture.md says what this module owns.
file(GLOB RFEKIT_MODAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rfekit_modal ${RFEKIT_MODAL_SOURCES})
add_library(rfekit::modal ALIAS rfekit_modal)
target_link_libraries(rfekit_modal PUBLIC rfekit::rfe Spectra::Spectra PRIVATE rfekit_options)
rfekit_module_includes(rfekit_modal modal)
