# One static library per concept folder (rb_core, rb_bsdf, ...), each with its
# own test binary, so a module builds and tests without the ones above it.
#
#   rb_module(NAME bsdf SOURCES a.cpp b.cpp DEPS rb_core
#             TESTS a_test.cpp [TEST_LABELS unit] [TEST_DEPS ...])
#
# TEST_LABELS: unit (fast, default), stat (statistical, seconds), slow.
function(rb_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS;TESTS;TEST_LABELS;TEST_DEPS" ${ARGN})
  set(target rb_${M_NAME})
  add_library(${target} STATIC ${M_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${M_DEPS} PRIVATE rb_warnings ${M_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${RB_UNITY_BUILD})
  if(M_TEST_LABELS MATCHES "slow|mpi" AND NOT RB_BUILD_SLOW_TESTS)
    set(M_TESTS "")
  endif()
  if(RB_BUILD_TESTS AND M_TESTS)
    if(NOT M_TEST_LABELS)
      set(M_TEST_LABELS unit)
    endif()
    add_executable(${target}_tests ${M_TESTS})
    target_link_libraries(${target}_tests PRIVATE ${target} ${M_TEST_DEPS} rb_warnings rb_test_main)
    gtest_discover_tests(${target}_tests PROPERTIES LABELS "${M_TEST_LABELS}" DISCOVERY_TIMEOUT 60
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(M_TEST_LABELS MATCHES "slow|python|mpi")
      add_dependencies(rb_slow_suite ${target}_tests)
    endif()
  endif()
endfunction()
