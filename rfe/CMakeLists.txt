# rfekit::rfe — docs/architecture.md says what this module owns.
file(GLOB RFEKIT_RFE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rfekit_rfe ${RFEKIT_RFE_SOURCES})
add_library(rfekit::rfe ALIAS rfekit_rfe)
target_link_libraries(rfekit_rfe PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD SuiteSparse::UMFPACK SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunlinsolspgmr_shared PRIVATE Spectra::Spectra rfekit_options)
rfekit_module_includes(rfekit_rfe rfe)
