# GoogleTest suites: tests/<module>/*_test.cpp -> one executable per module (rfekit_<module>_tests),
# registered with CTest test by test and labelled with the module's name. Files named
# *_slow_test.cpp go into a second executable labelled "<module>_slow" (the label regex "slow"
# matches it: left out of the sanitizer run).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(rfekit_test_support INTERFACE)
target_include_directories(rfekit_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(rfekit_test_support INTERFACE
  RFEKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RFEKIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RFEKIT_BINARY="$<TARGET_FILE:rfekit>")
target_link_libraries(rfekit_test_support INTERFACE GTest::gtest GTest::gtest_main GTest::gmock)

function(rfekit_add_test_suite module)
  file(GLOB all_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  file(GLOB slow_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_slow_test.cpp)
  set(fast_sources ${all_sources})
  if(slow_sources)
    list(REMOVE_ITEM fast_sources ${slow_sources})
  endif()
  foreach(kind fast slow)
    if(NOT ${kind}_sources)
      continue()
    endif()
    set(target rfekit_${module}_tests)
    # One label: gtest_discover_tests splits a list-valued PROPERTIES argument, so "tools;slow"
    # used to leave the slow tests labelled "tools" only (and run under the sanitizers). ctest's
    # -L/-LE take regular expressions: "slow" selects "tools_slow".
    set(labels ${module})
    if(kind STREQUAL "slow")
      set(target rfekit_${module}_slow_tests)
      set(labels ${module}_slow)
    endif()
    add_executable(${target} ${${kind}_sources})
    target_link_libraries(${target} PRIVATE ${ARGN} rfekit_test_support rfekit_options)
    if(module STREQUAL "tools")
      add_dependencies(${target} rfekit)  # the CLI tests run the binary
    endif()
    gtest_discover_tests(${target} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

rfekit_add_test_suite(rfe rfekit::rfe)
rfekit_add_test_suite(modal rfekit::modal)
rfekit_add_test_suite(crane rfekit::crane)
rfekit_add_test_suite(optim rfekit::optim)
rfekit_add_test_suite(tools rfekit::cli)

# The installed package (cmake/rfekit_install.cmake): tests/consumer built against a staging
# install with find_package(rfekit). Labelled consumer_slow: it configures and compiles a
# project (about half a minute), so the sanitizer run (which excludes "slow") leaves it out.
add_test(NAME consumer.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DRFEKIT=$<TARGET_FILE:rfekit> -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DPYTHON=$<$<BOOL:${RFEKIT_BUILD_PYTHON}>:${Python3_EXECUTABLE}>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer_slow TIMEOUT 600)

# The Python package (tools/python, docs/python.md): one pytest run per file of tests/python,
# with Debian's interpreter (the one the module was built for), labelled python; the examples'
# run (examples/python) is python_slow.
if(RFEKIT_BUILD_PYTHON)
  set(rfekit_python_env
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "RFEKIT_BINARY=$<TARGET_FILE:rfekit>"
      "RFEKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  file(GLOB rfekit_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${rfekit_python_tests})
    get_filename_component(name ${file} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    set(label python)
    if(name MATCHES "slow")
      set(label python_slow)
    endif()
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS ${label} TIMEOUT 300
                         ENVIRONMENT "${rfekit_python_env}")
  endforeach()
endif()

# The study's report.html in headless Chromium (Debian's chromium; .ci/run installs it): no
# console message, embedded figures, an animation that moves. Left out, with a message, when no
# chromium is found at configure time. Labelled tools_slow (a browser under ASan is not the point).
find_program(RFEKIT_CHROMIUM NAMES chromium chromium-browser)
if(RFEKIT_CHROMIUM)
  add_test(NAME report.in_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/report_browser_test.sh
                   $<TARGET_FILE:rfekit> ${RFEKIT_CHROMIUM} ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
  set_tests_properties(report.in_browser PROPERTIES LABELS tools_slow TIMEOUT 600 SKIP_RETURN_CODE 77)
else()
  message(STATUS "rfekit: no chromium found: the report's browser test (report.in_browser) is left out")
endif()

# A map file read back with h5py as a user's script would (docs/map.md): Debian's python3 with
# python3-h5py, not whatever python3 comes first on PATH; skipped (77) without h5py.
if(EXISTS /usr/bin/python3)
  add_test(NAME MapH5pyReadBack
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/map_h5py_check.py
                   $<TARGET_FILE:rfekit> ${CMAKE_CURRENT_BINARY_DIR}/map_h5py)
  set_tests_properties(MapH5pyReadBack PROPERTIES LABELS tools SKIP_RETURN_CODE 77)
endif()
