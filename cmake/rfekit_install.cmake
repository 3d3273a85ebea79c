# `cmake --install build/release [--prefix DIR]` (docs/python.md, "The C++ package"): the `rfekit`
# command, the libraries with their headers, the CMake package rfekit (find_package(rfekit) ->
# rfekit::rfe, rfekit::modal, rfekit::crane, rfekit::optim, rfekit::study, rfekit::io) and, when
# built, the Python module (tools/python/CMakeLists.txt installs it). Components: runtime (the
# command), development (libraries, headers, package), python (`cmake --install ... --component`).
include(CMakePackageConfigHelpers)

set(RFEKIT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/rfekit)

# The exported names are those of the aliases the build uses (rfekit_rfe -> rfekit::rfe).
# rfekit_options (warnings, the generated-header path) is exported too because the static
# libraries name it as a private link dependency; it carries no include path when installed.
set(rfekit_installed_libraries rfekit_rfe rfekit_modal rfekit_crane rfekit_optim rfekit_study
                               rfekit_io)
foreach(target ${rfekit_installed_libraries})
  string(REPLACE "rfekit_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
endforeach()
set_target_properties(rfekit_options PROPERTIES EXPORT_NAME options)
install(TARGETS ${rfekit_installed_libraries} rfekit_options EXPORT rfekitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
install(TARGETS rfekit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# Headers: every installed module's *.h under include/rfekit/<module path> (the paths the
# sources include them by), and the generated rfekit/version.h.
get_property(rfekit_modules GLOBAL PROPERTY RFEKIT_MODULES)
foreach(entry ${rfekit_modules})
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 target)
  list(GET entry 1 module_path)
  if(target IN_LIST rfekit_installed_libraries)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module_path}/
            DESTINATION ${RFEKIT_INSTALL_INCLUDEDIR}/${module_path}
            COMPONENT development FILES_MATCHING PATTERN "*.h")
  endif()
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/rfekit/version.h
        DESTINATION ${RFEKIT_INSTALL_INCLUDEDIR}/rfekit COMPONENT development)

install(EXPORT rfekitTargets NAMESPACE rfekit:: DESTINATION ${RFEKIT_INSTALL_CMAKEDIR}
        COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rfekitConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/rfekitConfig.cmake
                              INSTALL_DESTINATION ${RFEKIT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rfekitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rfekitConfig.cmake ${PROJECT_BINARY_DIR}/rfekitConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake
        DESTINATION ${RFEKIT_INSTALL_CMAKEDIR} COMPONENT development)
