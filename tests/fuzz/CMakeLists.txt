# libFuzzer targets for the two text readers (issue 7): the model-file loader and the drive-CSV
# reader. Only with -DRFEKIT_BUILD_FUZZERS=ON and clang; see docs/reliability.md for the commands.
# The targets compile the reader sources themselves (they depend on headers, toml++ and Eigen
# only), instrumented for coverage, address and undefined-behaviour checks; the rest of rfekit is
# not rebuilt.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RFEKIT_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

set(RFEKIT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)

# The built-in model text, generated here as tools/ does (model_file.cpp refers to it).
set(fuzz_embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_model.cpp)
add_custom_command(
  OUTPUT ${fuzz_embedded}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/examples/onshore.toml
          -DOUTPUT=${fuzz_embedded} -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/examples/onshore.toml ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding examples/onshore.toml for the fuzzers")

function(rfekit_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${RFEKIT_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${RFEKIT_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE rfekit_options Eigen3::Eigen tomlplusplus::tomlplusplus)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

rfekit_add_fuzzer(rfekit_model_file_fuzzer model_file_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/tools/model_file.cpp ${PROJECT_SOURCE_DIR}/tools/input_error.cpp
  ${fuzz_embedded})
rfekit_add_fuzzer(rfekit_drive_csv_fuzzer drive_csv_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/tools/drive_csv.cpp ${PROJECT_SOURCE_DIR}/tools/input_error.cpp)

# `fuzz_smoke` target: runs each fuzzer for RFEKIT_FUZZ_SECONDS on a fresh copy of its seeds
# (tests/fuzz/run_fuzzers.sh does the same from the command line).
set(RFEKIT_FUZZ_SECONDS 60 CACHE STRING "Seconds per fuzzer for the fuzz_smoke target")
add_custom_target(fuzz_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.sh ${CMAKE_CURRENT_BINARY_DIR}
          ${RFEKIT_FUZZ_SECONDS}
  DEPENDS rfekit_model_file_fuzzer rfekit_drive_csv_fuzzer
  USES_TERMINAL)
