# Core GPU tests: EGL context, GL utilities, the scene renderer (all need a GLES 3.2 context).
foreach(_t context_test gl_test camera_test scene_renderer_test depth_chunks_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.cpp)
    if(_t STREQUAL "camera_test")
      articover_add_test(NAME gpu_core_${_t} SOURCES ${_t}.cpp LIBS articover_gpu)
    else()
      articover_add_test(NAME gpu_core_${_t} SOURCES ${_t}.cpp LIBS articover_gpu articover_sim
                         ${GLESv2_LIBRARY} GL)
    endif()
    # Internal headers (gl/gl.h, scene_gpu.h) and the GL checks the library is built with.
    target_include_directories(gpu_core_${_t} PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
    target_compile_definitions(gpu_core_${_t} PRIVATE ARTICOVER_GL_CHECKS=1
                               ARTICOVER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  endif()
endforeach()
