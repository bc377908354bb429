rb_module(NAME sampling
  SOURCES warp.cpp
  DEPS rb_core
  TESTS warp_test.cpp)
target_include_directories(rb_sampling PUBLIC ${PCG_INCLUDE_DIR})
