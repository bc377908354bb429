# Operator A of SK98 §4 (--method light) and classic light tracing (--method lighttrace).
rb_module(NAME light
  SOURCES light_vertex.cpp splat.cpp direct_view.cpp single_ray.cpp light_path.cpp light_integrator.cpp
  DEPS rb_scene rb_image rb_geometry rb_sampling TBB::tbb
  TESTS light_furnace_test.cpp light_chain_test.cpp light_cornell_test.cpp light_environment_test.cpp
  TEST_LABELS stat
  TEST_DEPS rb_path_tracer)
