# The paper's scenes (docs/scenes.md) rendered by the ray-bundle method: a
# stat-labelled smoke test that lives outside src/rb/scene because it links
# the transport module.
add_executable(scenes_render_tests scenes_render_test.cpp)
target_link_libraries(scenes_render_tests PRIVATE rb_bundle rb_scene GTest::gtest_main rb_warnings)
gtest_discover_tests(scenes_render_tests PROPERTIES LABELS stat DISCOVERY_TIMEOUT 60)
