# articover_gpu: the paper's algorithms on OpenGL ES 3.2 through headless EGL, each with its CPU
# implementation. Public headers include no EGL/GLES header. Depends on core (the world description) only:
# never on the simulation, Bullet or OMPL.
articover_embed_shaders(OUT_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
                        DIR ${PROJECT_SOURCE_DIR}/shaders)
file(GLOB ARTICOVER_GPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/cpu/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/gl/*.cpp)
add_library(articover_gpu STATIC ${ARTICOVER_GPU_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
target_include_directories(articover_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The EDT's square-root loop vectorises only when sqrt need not set errno (its arguments are
# never negative; gpu/src/cpu/edt.cpp).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/cpu/edt.cpp PROPERTIES
                            COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(articover_gpu PUBLIC articover_core
                      PRIVATE ${EGL_LIBRARY} ${GLESv2_LIBRARY} Threads::Threads)
if(ARTICOVER_GL_CHECKS)
  target_compile_definitions(articover_gpu PRIVATE ARTICOVER_GL_CHECKS=1)
endif()
