# Embree stays PRIVATE: only ray_caster.cpp includes rtcore.h.
rb_module(NAME geometry
  SOURCES patch.cpp camera.cpp ray_caster.cpp
  DEPS rb_core
  PRIVATE_DEPS embree
  TESTS ray_caster_test.cpp camera_test.cpp
  TEST_DEPS rb_sampling TBB::tbb)
# Its Embree handles live in an anonymous namespace and RayCaster::Impl holds
# them; inside a unity source GCC takes that for a header (-Wsubobject-linkage).
set_source_files_properties(ray_caster.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
