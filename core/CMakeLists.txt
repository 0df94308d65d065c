# articover_core: what every other target shares and nothing of the simulation: the error kinds,
# the immutable world description (World, WorldState, CoverageState), images and PNG files,
# strict number parsing, the strict YAML mapping reader and a stopwatch. Depends on Eigen
# publicly (the world's types) and on libpng, yaml-cpp and nlohmann-json (the field tables' JSON).
file(GLOB ARTICOVER_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(articover_core STATIC ${ARTICOVER_CORE_SOURCES})
target_include_directories(articover_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(articover_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                                     PRIVATE PNG::PNG)
