# rfekit::crane — what every crane shares (crane/*.cpp) and one folder per crane kind
# (crane/<kind>/*.cpp, picked up here: a new kind needs no change to this file).
file(GLOB_RECURSE RFEKIT_CRANE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rfekit_crane ${RFEKIT_CRANE_SOURCES})
add_library(rfekit::crane ALIAS rfekit_crane)
target_link_libraries(rfekit_crane PUBLIC rfekit::modal rfekit::optim PRIVATE rfekit_options)
rfekit_module_includes(rfekit_crane crane)
