cmake_minimum_required(VERSION 3.25)
project(rfekit VERSION 0.1.0 DESCRIPTION "Crane motion planning by dynamic optimisation on RFE boom models" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RFEKIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RFEKIT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(RFEKIT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(RFEKIT_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
# RFEKIT_BUILD_PYTHON (the Python module of tools/python, docs/python.md) is defined below, on by
# default when pybind11 and the Python development files are found.

# Position-independent code everywhere: the static libraries go into the Python module (a shared
# object) and into consumers' shared libraries after `cmake --install`.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

# Dependencies: Debian 12 packages only (see docs/building.md and tools/quickstart.sh).
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(SuiteSparse REQUIRED)            # cmake/FindSuiteSparse.cmake (CHOLMOD, UMFPACK)
find_package(Spectra REQUIRED CONFIG)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(tomlplusplus 3 REQUIRED CONFIG)
find_package(SUNDIALS 6 REQUIRED CONFIG)
# NLopt: libnlopt-cxx-dev (nlopt.hpp) and libnlopt-dev each install a config; use whichever is
# found through the NLOPT_LIBRARIES it sets (NLopt::nlopt_cxx or NLopt::nlopt; nlopt.hpp is inline).
find_package(NLopt 2.7 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
# Maps of base functions (docs/map.md): HDF5's C library (libhdf5-dev; the serial flavour), and
# MPI (libopenmpi-dev) when present for `mpirun -np N rfekit map build`.
# (Both find modules probe with a C compiler.)
enable_language(C)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
option(RFEKIT_WITH_MPI "Build `rfekit map build` with MPI when an MPI library is found" ON)
set(RFEKIT_HAVE_MPI OFF)
if(RFEKIT_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(RFEKIT_HAVE_MPI ON)
  endif()
endif()
message(STATUS "rfekit: HDF5 ${HDF5_VERSION}, MPI ${RFEKIT_HAVE_MPI}")

# Python (tools/python): Debian's interpreter, whose site-packages hold Debian's numpy and pytest,
# even when another python3 (pyenv, a virtualenv) comes first on PATH; -DPython3_EXECUTABLE=...
# picks another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the rfekit module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)  # pybind11 uses the Python3 found above
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(rfekit_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(rfekit_python_default ON)
endif()
option(RFEKIT_BUILD_PYTHON "Build the Python module rfekit (tools/python; pybind11)" ${rfekit_python_default})
if(RFEKIT_BUILD_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "RFEKIT_BUILD_PYTHON is ON but Python 3 (development files) or pybind11 "
                        "was not found: install python3-dev pybind11-dev python3-numpy")
  endif()
  message(STATUS "rfekit Python module: ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
                 "pybind11 ${pybind11_VERSION}), installs into ${Python3_SITEARCH} unless "
                 "RFEKIT_PYTHON_INSTALL_DIR says otherwise")
else()
  message(STATUS "rfekit Python module: not built (RFEKIT_BUILD_PYTHON=OFF, or pybind11-dev / "
                 "python3-dev not found)")
endif()

# Common compile settings for every rfekit target.
add_library(rfekit_options INTERFACE)
target_compile_options(rfekit_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(RFEKIT_WARNINGS_AS_ERRORS)
  target_compile_options(rfekit_options INTERFACE -Werror)
endif()
target_compile_definitions(rfekit_options INTERFACE $<$<CONFIG:Debug>:_GLIBCXX_ASSERTIONS>)
target_include_directories(rfekit_options INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)

# The dependency rule, enforced by include paths (docs/architecture.md): every module's headers
# are reachable only through its own include root, build/include/<target>/<module path>, a link
# to the module's folder. A target sees its own headers and those of the targets it links, so a
# module that includes a header of a module above it, or of one it does not depend on, does not
# compile. (Tests and benchmarks see everything: they are not modules.)
# Installed, every module's headers sit under one root, <prefix>/include/rfekit/<module path>
# (rfekit_install), so "rfe/beam.h" and "tools/study/solve.h" resolve there as in the build tree.
set(RFEKIT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/rfekit)
function(rfekit_module_includes target module_path)
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  get_filename_component(parent ${root}/${module_path} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(NOT EXISTS ${root}/${module_path})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${module_path} ${root}/${module_path} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>
                                              $<INSTALL_INTERFACE:${RFEKIT_INSTALL_INCLUDEDIR}>)
  set_property(GLOBAL APPEND PROPERTY RFEKIT_MODULES "${target}|${module_path}")
endfunction()

configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/rfekit/version.h @ONLY)

add_subdirectory(rfe)
add_subdirectory(modal)
add_subdirectory(crane)
add_subdirectory(optim)
add_subdirectory(tools)
include(cmake/rfekit_install.cmake)  # cmake --install: CLI, libraries, headers, CMake package

if(RFEKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RFEKIT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(RFEKIT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)  # libFuzzer targets (clang only), docs/reliability.md
endif()
