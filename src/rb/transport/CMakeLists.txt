# One folder per transport operator; methods.cpp is the name table.
add_subdirectory(path_tracer)
add_subdirectory(bundle)
add_subdirectory(light)
rb_module(NAME transport
  SOURCES methods.cpp resume.cpp
  DEPS rb_path_tracer rb_bundle rb_light rb_render
  TESTS methods_test.cpp image_sum_test.cpp resume_test.cpp)
