# A project that uses an installed rfekit (tests/consumer/run_consumer_test.cmake builds it
# against a staging install): find_package(rfekit) and one target linking rfekit::study.
cmake_minimum_required(VERSION 3.25)
project(rfekit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(rfekit 0.1 REQUIRED CONFIG)
add_executable(rfekit_consumer main.cpp)
target_link_libraries(rfekit_consumer PRIVATE rfekit::study)
