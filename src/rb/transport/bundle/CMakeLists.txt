# Operator B: global ray-bundle stochastic iteration (SK98 §5).
rb_module(NAME bundle
  SOURCES
    bundle_options.cpp
    bundle_memory.cpp
    direct_light.cpp
    visibility_map.cpp
    patch_state.cpp
    exact_engine.cpp
    painter_engine.cpp
    transfer.cpp
    reflection.cpp
    semi_iteration.cpp
    item_buffer.cpp
    eye_gather.cpp
    final_gather.cpp
    eye_estimate.cpp
    bundle_iteration.cpp
    bundle_integrator.cpp
  DEPS rb_scene rb_image rb_render TBB::tbb
  TESTS
    item_buffer_test.cpp
    eye_estimate_test.cpp
    visibility_map_test.cpp
    engine_test.cpp
    eye_gather_test.cpp
    furnace_test.cpp
    determinism_test.cpp
    direct_light_test.cpp
    scheme_test.cpp
    indirect_average_test.cpp
  TEST_LABELS stat
  TEST_DEPS rb_path_tracer)

# Cross-method comparison with the path tracer: minutes, so its own binary and label.
# The suites whose tests share a path-traced reference run as one process each,
# which makes the reference once; the rest one process per test.
if(RB_BUILD_TESTS AND RB_BUILD_SLOW_TESTS)
  add_executable(rb_bundle_slow_tests cornell_test.cpp scheme_cornell_test.cpp indirect_test.cpp environment_test.cpp)
  target_link_libraries(rb_bundle_slow_tests PRIVATE rb_bundle rb_path_tracer rb_warnings rb_test_main)
  # Longest first: ctest -j starts the tests of higher COST first.
  set(shared_reference_suites IndirectSlow CornellSlow GlowingBoxSlow)
  list(JOIN shared_reference_suites ".*:" shared_filter)
  gtest_discover_tests(rb_bundle_slow_tests TEST_FILTER "-${shared_filter}.*" PROPERTIES LABELS slow
    DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(cost 3000)
  foreach(suite ${shared_reference_suites})
    add_test(NAME ${suite} COMMAND rb_bundle_slow_tests --gtest_filter=${suite}.*
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${suite} PROPERTIES LABELS slow COST ${cost})
    math(EXPR cost "${cost} - 1000")
  endforeach()
  add_dependencies(rb_slow_suite rb_bundle_slow_tests)
endif()
