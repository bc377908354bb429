# Embree stays PRIVATE: only ray_caster.cpp includes rtcore.h.
rb_module(NAME geometry
  SOURCES patch.cpp camera.cpp ray_caster.cpp
  DEPS rb_core
  PRIVATE_DEPS embree
  TESTS ray_caster_test.cpp camera_test.cpp
  TEST_DEPS rb_sampling TBB::tbb)
