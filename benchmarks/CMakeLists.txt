# Google Benchmark programs: benchmarks/*_benchmark.cpp, one executable each. Built, never run by
# ctest; see docs/benchmarks.md for how to run them and the figures measured.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rfekit::cli benchmark::benchmark rfekit_options)
endforeach()
