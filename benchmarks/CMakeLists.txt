# Google Benchmark programs: benchmarks/*_benchmark.cpp, one executable each. Built, never run by
# ctest; see docs/benchmarks.md for how to run them and the figures measured.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
# mujoco_chain_benchmark: rfekit's chain beside MuJoCo (Debian's libmujoco-dev), only when CMake
# finds it; nothing else needs MuJoCo (tools/quickstart.sh does not install it).
list(FILTER bench_sources EXCLUDE REGEX "/mujoco_chain_benchmark\\.cpp$")
# The header and the library directly: Debian's mujocoConfig.cmake names /usr/include/libqhull_r,
# which exists only with libqhull-dev installed, and CMake refuses the imported target without it.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(mujoco_chain_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_chain_benchmark.cpp)
  target_include_directories(mujoco_chain_benchmark SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_chain_benchmark
                        PRIVATE rfekit::cli ${MUJOCO_LIBRARY} benchmark::benchmark rfekit_options)
  message(STATUS "MuJoCo found (${MUJOCO_LIBRARY}): building benchmarks/mujoco_chain_benchmark")
endif()
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rfekit::cli benchmark::benchmark rfekit_options)
endforeach()
