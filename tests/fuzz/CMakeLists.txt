# libFuzzer targets for the text readers (issue 7): the model-file loader (every crane kind's
# loader behind the registry), the drive-CSV reader, and the command-line parser with every
# subcommand's options (issue 17). Only with -DRFEKIT_BUILD_FUZZERS=ON and clang; see docs/reliability.md for the commands.
# The targets link rfekit::io (the model-file layer, the crane-kind registry and, through it,
# each kind's loader in rfekit::crane). The libraries that hold the readers, rfekit::io and
# rfekit::crane, are compiled with coverage instrumentation (-fsanitize=fuzzer-no-link) and the
# address and undefined-behaviour checks, so that libFuzzer sees the readers' branches; this
# happens in the fuzz build only (this file is read only with RFEKIT_BUILD_FUZZERS=ON).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RFEKIT_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

# Eigen's and Spectra's code is left out of the coverage instrumentation (coverage_ignorelist.txt:
# the modal analysis of the loaders' checks dominated the model-file fuzzer's time).
set(RFEKIT_FUZZ_IGNORE -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignorelist.txt)
set(RFEKIT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g ${RFEKIT_FUZZ_IGNORE})
set(RFEKIT_FUZZ_LIBRARY_FLAGS -fsanitize=fuzzer-no-link,address,undefined
                              -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
                              ${RFEKIT_FUZZ_IGNORE})

# The readers' libraries, instrumented; whatever links them (the fuzzers, and the rfekit
# executable of this build) links the sanitizer runtimes.
foreach(library rfekit_io rfekit_crane rfekit_cli)
  target_compile_options(${library} PRIVATE ${RFEKIT_FUZZ_LIBRARY_FLAGS})
  target_link_options(${library} INTERFACE -fsanitize=address,undefined)
  # An edited ignore list recompiles what it instruments.
  get_target_property(sources ${library} SOURCES)
  get_target_property(source_dir ${library} SOURCE_DIR)
  set_property(SOURCE ${sources} DIRECTORY ${source_dir} APPEND PROPERTY OBJECT_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignorelist.txt)
endforeach()

function(rfekit_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${RFEKIT_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${RFEKIT_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE rfekit::io rfekit_options)
endfunction()

rfekit_add_fuzzer(rfekit_model_file_fuzzer model_file_fuzzer.cpp)
rfekit_add_fuzzer(rfekit_drive_csv_fuzzer drive_csv_fuzzer.cpp)
rfekit_add_fuzzer(rfekit_command_line_fuzzer command_line_fuzzer.cpp)
target_link_libraries(rfekit_command_line_fuzzer PRIVATE rfekit::cli)

# `fuzz_smoke` target: runs each fuzzer for RFEKIT_FUZZ_SECONDS on a fresh copy of its seeds
# (tests/fuzz/run_fuzzers.sh does the same from the command line).
set(RFEKIT_FUZZ_SECONDS 60 CACHE STRING "Seconds per fuzzer for the fuzz_smoke target")
add_custom_target(fuzz_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.sh ${CMAKE_CURRENT_BINARY_DIR}
          ${RFEKIT_FUZZ_SECONDS}
  DEPENDS rfekit_model_file_fuzzer rfekit_drive_csv_fuzzer rfekit_command_line_fuzzer
  USES_TERMINAL)
