# One folder per transport operator; methods.cpp is the name table.
add_subdirectory(path_tracer)
add_subdirectory(bundle)
add_subdirectory(light)
rb_module(NAME transport
  SOURCES methods.cpp resume.cpp
  DEPS rb_path_tracer rb_bundle rb_light rb_render
  TESTS methods_test.cpp image_sum_test.cpp resume_test.cpp)

# Ranks merged against one long chain, every method: seconds, label stat.
if(RB_BUILD_TESTS)
  add_executable(rb_transport_stat_tests rank_merge_test.cpp)
  target_link_libraries(rb_transport_stat_tests PRIVATE rb_transport rb_warnings rb_test_main)
  gtest_discover_tests(rb_transport_stat_tests PROPERTIES LABELS stat DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
