# rfekit::optim — docs/architecture.md says what this module owns.
file(GLOB RFEKIT_OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rfekit_optim ${RFEKIT_OPTIM_SOURCES})
add_library(rfekit::optim ALIAS rfekit_optim)
target_link_libraries(rfekit_optim PUBLIC Eigen3::Eigen ${NLOPT_LIBRARIES} Threads::Threads PRIVATE rfekit_options)
rfekit_module_includes(rfekit_optim optim)
