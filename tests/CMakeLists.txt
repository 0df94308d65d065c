# Test tiers by label: "cpu" tests need nothing, "gl" tests need a GLES 3.2 context (llvmpipe in
# CI). A GL test that cannot get a context FAILS; it never skips.
#   articover_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [GL])
function(articover_add_test)
  cmake_parse_arguments(ARG "GL" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${ARG_NAME} PRIVATE
    ARTICOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ARTICOVER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(ARG_GL)
    set(_label gl)
  else()
    set(_label cpu)
  endif()
  # Coverable bounds that runs compute are cached in the build tree, never in the user's home.
  # DISCOVERY_TIMEOUT is a keyword of its own: inside PROPERTIES it would end that list early.
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES LABELS ${_label}
                       ENVIRONMENT "ARTICOVER_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")
endfunction()

file(GLOB _test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _test_dirs)
foreach(_d IN LISTS _test_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
