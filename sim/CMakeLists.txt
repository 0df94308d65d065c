# articover_sim: the world model (immutable World, mutable WorldState), its loaders (world YAML,
# URDF, Collada compat, meshes via assimp) and the Bullet simulation. Bullet is a PRIVATE
# dependency: no public header includes it.
# src/generator/: the world builder (shipped worlds and seeded kitchens), one file per concern.
file(GLOB ARTICOVER_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/generator/*.cpp)
add_library(articover_sim STATIC ${ARTICOVER_SIM_SOURCES})
target_include_directories(articover_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(articover_sim
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::BULLET assimp::assimp yaml-cpp tinyxml2::tinyxml2 PNG::PNG ZLIB::ZLIB Threads::Threads)
