# The Python module `articover` (docs/python.md): the compiled part _articover (pybind11) and
# the pure-Python package around it, assembled in ${CMAKE_BINARY_DIR}/python so that
# PYTHONPATH=build/python python3 -c "import articover" works after the normal build.
set(ARTICOVER_PYTHON_OUT ${PROJECT_BINARY_DIR}/python/articover)
# NO_EXTRAS: no LTO (its serial-compilation warning) and no stripping (readable backtraces).
pybind11_add_module(_articover MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_articover PRIVATE articover_experiments)
set_target_properties(_articover PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARTICOVER_PYTHON_OUT})

file(GLOB ARTICOVER_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/articover/*.py)
set(_copied)
foreach(_f ${ARTICOVER_PY_SOURCES})
  get_filename_component(_n ${_f} NAME)
  add_custom_command(OUTPUT ${ARTICOVER_PYTHON_OUT}/${_n}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_f} ${ARTICOVER_PYTHON_OUT}/${_n}
                     DEPENDS ${_f} VERBATIM)
  list(APPEND _copied ${ARTICOVER_PYTHON_OUT}/${_n})
endforeach()
add_custom_target(articover_python_package ALL DEPENDS ${_copied})
add_dependencies(_articover articover_python_package)

if(ARTICOVER_BUILD_TESTS)
  # Python tests (label python): unittest modules under tests/, run by the build's interpreter
  # with the built package first on the path.
  file(GLOB ARTICOVER_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(_t ${ARTICOVER_PY_TESTS})
    get_filename_component(_name ${_t} NAME_WE)
    add_test(NAME python.${_name}
             COMMAND ${Python3_EXECUTABLE} -m unittest -v ${_name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${_name} PROPERTIES LABELS "python;gl" TIMEOUT 1500
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ARTICOVER_CLI=${PROJECT_BINARY_DIR}/bin/articover;ARTICOVER_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARTICOVER_TEST_TMP=${PROJECT_BINARY_DIR}/test-tmp/python;ARTICOVER_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache;ARTICOVER_PYTHON=${Python3_EXECUTABLE}")
  endforeach()
endif()
