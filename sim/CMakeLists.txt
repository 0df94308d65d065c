# articover_sim: the world's loaders (world YAML, URDF, Collada compat, meshes via assimp), the
# seeded world generator and the Bullet simulation of the world model (core/). Bullet is a PRIVATE
# dependency: no public header includes it.
# src/generator/: the world builder (shipped worlds and seeded kitchens), one file per concern.
file(GLOB ARTICOVER_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/generator/*.cpp)
add_library(articover_sim STATIC ${ARTICOVER_SIM_SOURCES})
# The world builder and the file readers run once per command, not per step.
file(GLOB _generator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/generator/*.cpp)
set(_reader_sources collada_compat compose default_start loader loader_common mesh_import
                    primitives up_axis urdf yaml_world)
list(TRANSFORM _reader_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/)
list(TRANSFORM _reader_sources APPEND .cpp)
articover_optimize_lightly_sources(${_generator_sources} ${_reader_sources})
target_include_directories(articover_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(articover_sim
  PUBLIC articover_core
  PRIVATE PkgConfig::BULLET assimp::assimp yaml-cpp tinyxml2::tinyxml2 ZLIB::ZLIB Threads::Threads)
