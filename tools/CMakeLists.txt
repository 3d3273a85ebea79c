# tools/: three libraries on top of the modules, dependencies pointing down (study <- io <- cli):
#   rfekit::study  tools/study/  the studies as a library (optimise + verify, reduction, bench); no I/O
#   rfekit::io     tools/io/     model files and the crane-kind registry, outputs, plots, reports
#   rfekit::cli    tools/cli/    the `rfekit` command line (option parsing, calls, messages)
# and the `rfekit` executable (tools/cli/main.cpp); beside the CLI, the Python module
#   tools/python/  `import rfekit` (pybind11), built with RFEKIT_BUILD_PYTHON

file(GLOB RFEKIT_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
add_library(rfekit_study ${RFEKIT_STUDY_SOURCES})
add_library(rfekit::study ALIAS rfekit_study)
target_link_libraries(rfekit_study PUBLIC rfekit::crane rfekit::optim PRIVATE rfekit_options)
rfekit_module_includes(rfekit_study tools/study)

# The built-in default model is examples/onshore.toml, embedded at build time.
set(RFEKIT_EMBEDDED_MODEL ${PROJECT_SOURCE_DIR}/examples/onshore.toml)
set(RFEKIT_EMBEDDED_CPP ${PROJECT_BINARY_DIR}/generated/rfekit/builtin_model.cpp)
add_custom_command(
  OUTPUT ${RFEKIT_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${RFEKIT_EMBEDDED_MODEL} -DOUTPUT=${RFEKIT_EMBEDDED_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${RFEKIT_EMBEDDED_MODEL} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding examples/onshore.toml as the built-in model")

file(GLOB RFEKIT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(rfekit_io ${RFEKIT_IO_SOURCES} ${RFEKIT_EMBEDDED_CPP})
add_library(rfekit::io ALIAS rfekit_io)
target_link_libraries(rfekit_io PUBLIC rfekit::study tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json PRIVATE rfekit_options)
rfekit_module_includes(rfekit_io tools/io)
# Map files (tools/io/map_file.cpp) use the HDF5 C API; Debian's serial flavour is enough (only
# one process writes a map file). Linked by path, not through FindHDF5's target, so that the
# installed package (cmake/rfekit_install.cmake) needs no find_dependency(HDF5): FindHDF5 wants a
# C compiler, which a C++ consumer need not enable.
target_include_directories(rfekit_io PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(rfekit_io PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(rfekit_io PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(rfekit_io PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                                            $<INSTALL_INTERFACE:${RFEKIT_INSTALL_INCLUDEDIR}>)

file(GLOB RFEKIT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM RFEKIT_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(rfekit_cli ${RFEKIT_CLI_SOURCES})
add_library(rfekit::cli ALIAS rfekit_cli)
target_link_libraries(rfekit_cli PUBLIC rfekit::io Boost::program_options PRIVATE rfekit_options)
rfekit_module_includes(rfekit_cli tools/cli)
# `rfekit map build` under mpirun (tools/cli/map_command.cpp): optional.
if(RFEKIT_HAVE_MPI)
  target_link_libraries(rfekit_cli PRIVATE MPI::MPI_C)
  # The C API only: without these, mpi.h pulls in the deprecated C++ bindings (another library).
  target_compile_definitions(rfekit_cli PRIVATE RFEKIT_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

add_executable(rfekit cli/main.cpp)
target_link_libraries(rfekit PRIVATE rfekit::cli rfekit_options)

# The Python module `rfekit` (docs/python.md): on top of rfekit::io, beside the CLI (not on it).
if(RFEKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
