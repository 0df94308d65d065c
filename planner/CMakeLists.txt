# articover_planner: greedy NBV over articulation configurations (Eq. 1-2), orientation search,
# OMPL base-path validation. Sees the GPU through articover_gpu's GL-free interfaces.
file(GLOB ARTICOVER_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(ARTICOVER_PLANNER_SOURCES)
  add_library(articover_planner STATIC ${ARTICOVER_PLANNER_SOURCES})
  target_include_directories(articover_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(articover_planner PUBLIC articover_gpu articover_sim nlohmann_json::nlohmann_json
                        PRIVATE ${OMPL_LIBRARIES})
else()
  add_library(articover_planner INTERFACE)
  target_include_directories(articover_planner INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(articover_planner INTERFACE articover_gpu articover_sim nlohmann_json::nlohmann_json)
endif()
