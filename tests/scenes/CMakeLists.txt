# The paper's scenes (docs/scenes.md) rendered by the ray-bundle method: a
# stat-labelled smoke test that lives outside src/rb/scene because it links
# the transport module.
add_executable(scenes_render_tests scenes_render_test.cpp)
target_link_libraries(scenes_render_tests PRIVATE rb_bundle rb_scene rb_test_main rb_warnings)
gtest_discover_tests(scenes_render_tests PROPERTIES LABELS stat DISCOVERY_TIMEOUT 60)

# The same scene in two formats, and the default view, rendered by the path tracer.
add_executable(formats_render_tests formats_render_test.cpp)
target_link_libraries(formats_render_tests PRIVATE rb_path_tracer rb_scene rb_test_main rb_warnings)
target_compile_definitions(formats_render_tests PRIVATE RB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(formats_render_tests PROPERTIES LABELS stat DISCOVERY_TIMEOUT 60)
