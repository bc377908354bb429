# Operator A of SK98 §4 (--method light) and classic light tracing (--method lighttrace).
rb_module(NAME light
  SOURCES light_vertex.cpp splat.cpp direct_view.cpp single_ray.cpp light_path.cpp light_integrator.cpp
  DEPS rb_scene rb_image rb_geometry rb_sampling TBB::tbb
  TESTS light_furnace_test.cpp light_chain_test.cpp light_environment_test.cpp
  TEST_LABELS stat
  TEST_DEPS rb_path_tracer)

# Cross-method comparison with the path tracer on the Cornell box: a minute in the
# optimized build, so the slow label (it runs there, not under the sanitizers).
# One process per suite: its two tests share one path-traced reference.
if(RB_BUILD_TESTS AND RB_BUILD_SLOW_TESTS)
  add_executable(rb_light_slow_tests light_cornell_test.cpp)
  target_link_libraries(rb_light_slow_tests PRIVATE rb_light rb_path_tracer rb_warnings rb_test_main)
  foreach(suite LightCornell LightCornellMaterials)
    add_test(NAME ${suite} COMMAND rb_light_slow_tests --gtest_filter=${suite}.*
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${suite} PROPERTIES LABELS slow)
  endforeach()
  add_dependencies(rb_slow_suite rb_light_slow_tests)
endif()
