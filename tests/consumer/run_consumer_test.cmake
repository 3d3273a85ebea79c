# ctest's consumer test (tests/CMakeLists.txt): install rfekit's development component into a
# staging prefix under the build tree, configure and build tests/consumer against it with
# find_package(rfekit), and run it with the objective `rfekit simulate --boom rigid` reports.
# With -D PYTHON (the interpreter of the Python module) the python component is installed too
# (under DESTDIR, as a packager would) and imported from there for the same simulation.
# -D BUILD_DIR (rfekit's build tree), SOURCE_DIR (rfekit's sources), RFEKIT (the CLI),
# GENERATOR, CXX_COMPILER.
set(work ${BUILD_DIR}/consumer-test)
file(REMOVE_RECURSE ${work})
set(stage ${work}/stage)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${stage}
                        --component development
                COMMAND_ERROR_IS_FATAL ANY OUTPUT_QUIET)
if(EXISTS ${stage}/include/rfekit/tools/cli OR EXISTS ${stage}/include/rfekit/tools/python)
  message(FATAL_ERROR "the install holds the CLI's or the Python module's headers")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${work}/build
                        -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${stage}
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${work}/build COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${RFEKIT} simulate ${SOURCE_DIR}/examples/onshore.toml --boom rigid
                        --quiet --out ${work}/cli
                COMMAND_ERROR_IS_FATAL ANY)
file(READ ${work}/cli/summary.json summary)
string(JSON objective GET "${summary}" objective)
execute_process(COMMAND ${work}/build/rfekit_consumer ${objective} COMMAND_ERROR_IS_FATAL ANY)

if(PYTHON)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${work}/destdir
                          ${CMAKE_COMMAND} --install ${BUILD_DIR} --component python
                  COMMAND_ERROR_IS_FATAL ANY OUTPUT_QUIET)
  file(GLOB_RECURSE init ${work}/destdir/__init__.py)
  list(FILTER init INCLUDE REGEX "/rfekit/__init__.py$")
  list(LENGTH init found)
  if(NOT found EQUAL 1)
    message(FATAL_ERROR "the python component installed ${found} packages rfekit: ${init}")
  endif()
  cmake_path(GET init PARENT_PATH package)
  cmake_path(GET package PARENT_PATH site)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} -c
            "import sys, rfekit; assert rfekit.__file__.startswith(sys.argv[1]), rfekit.__file__; \
r = rfekit.simulate(rfekit.load_model(sys.argv[2]), boom='rigid'); \
assert r.objective == float(sys.argv[3]), (r.objective, sys.argv[3])"
            ${site} ${SOURCE_DIR}/examples/onshore.toml ${objective}
    COMMAND_ERROR_IS_FATAL ANY)
endif()
