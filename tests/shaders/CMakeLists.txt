# Every shader in shaders/ (globbed when the test RUNS, so new shaders are covered without
# touching this file): offline ESSL 3.20 validation with glslangValidator (cpu label) and
# compile + link through the real driver (gl label).
articover_add_test(NAME shaders_glslang_test SOURCES glslang_test.cpp shader_files.cpp
                   LIBS articover_gpu)
articover_add_test(NAME shaders_gl_compile_test SOURCES gl_compile_test.cpp shader_files.cpp
                   LIBS articover_gpu ${GLESv2_LIBRARY} GL)
foreach(_t shaders_glslang_test shaders_gl_compile_test)
  target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
  target_compile_definitions(${_t} PRIVATE ARTICOVER_GL_CHECKS=1
                             ARTICOVER_GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}")
endforeach()
