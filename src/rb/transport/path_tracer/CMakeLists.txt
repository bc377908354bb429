# The reference path tracer (BSDF sampling + NEE with MIS), owned by the path_tracer module.
rb_module(NAME path_tracer
  SOURCES path_kernel.cpp path_tracer.cpp
  DEPS rb_scene rb_image rb_geometry rb_sampling TBB::tbb
  TESTS furnace_test.cpp cornell_test.cpp determinism_test.cpp environment_test.cpp
  TEST_LABELS stat)
