# tools/: the rfekit command line and the glue that ties the modules together.
# rfekit_tools is the library part (model files, studies, outputs) so that tests can link it;
# main.cpp is only the entry point.
file(GLOB RFEKIT_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RFEKIT_TOOLS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

# The built-in default model is examples/onshore.toml, embedded at build time.
set(RFEKIT_EMBEDDED_MODEL ${PROJECT_SOURCE_DIR}/examples/onshore.toml)
set(RFEKIT_EMBEDDED_CPP ${PROJECT_BINARY_DIR}/generated/rfekit/builtin_model.cpp)
add_custom_command(
  OUTPUT ${RFEKIT_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${RFEKIT_EMBEDDED_MODEL} -DOUTPUT=${RFEKIT_EMBEDDED_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${RFEKIT_EMBEDDED_MODEL} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding examples/onshore.toml as the built-in model")

add_library(rfekit_tools ${RFEKIT_TOOLS_SOURCES} ${RFEKIT_EMBEDDED_CPP})
add_library(rfekit::tools ALIAS rfekit_tools)
target_link_libraries(rfekit_tools PUBLIC rfekit::crane rfekit::optim tomlplusplus::tomlplusplus
                      Boost::program_options nlohmann_json::nlohmann_json PRIVATE rfekit_options)
target_include_directories(rfekit_tools PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)

add_executable(rfekit main.cpp)
target_link_libraries(rfekit PRIVATE rfekit::tools rfekit_options)
