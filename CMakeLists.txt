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
if(NOT TARGET hdf5::hdf5)
  add_library(hdf5::hdf5 INTERFACE IMPORTED)
  target_include_directories(hdf5::hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(hdf5::hdf5 INTERFACE ${HDF5_LIBRARIES})
  target_compile_definitions(hdf5::hdf5 INTERFACE ${HDF5_DEFINITIONS})
endif()
option(RFEKIT_WITH_MPI "Build `rfekit map build` with MPI when an MPI library is found" ON)
set(RFEKIT_HAVE_MPI OFF)
if(RFEKIT_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(RFEKIT_HAVE_MPI ON)
  endif()
endif()
message(STATUS "rfekit: HDF5 ${HDF5_VERSION}, MPI ${RFEKIT_HAVE_MPI}")

# Common compile settings for every rfekit target.
add_library(rfekit_options INTERFACE)
target_compile_options(rfekit_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(RFEKIT_WARNINGS_AS_ERRORS)
  target_compile_options(rfekit_options INTERFACE -Werror)
endif()
target_compile_definitions(rfekit_options INTERFACE $<$<CONFIG:Debug>:_GLIBCXX_ASSERTIONS>)
target_include_directories(rfekit_options INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The dependency rule, enforced by include paths (docs/architecture.md): every module's headers
# are reachable only through its own include root, build/include/<target>/<module path>, a link
# to the module's folder. A target sees its own headers and those of the targets it links, so a
# module that includes a header of a module above it, or of one it does not depend on, does not
# compile. (Tests and benchmarks see everything: they are not modules.)
function(rfekit_module_includes target module_path)
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  get_filename_component(parent ${root}/${module_path} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(NOT EXISTS ${root}/${module_path})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${module_path} ${root}/${module_path} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${root})
endfunction()

configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/rfekit/version.h @ONLY)

add_subdirectory(rfe)
add_subdirectory(modal)
add_subdirectory(crane)
add_subdirectory(optim)
add_subdirectory(tools)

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
