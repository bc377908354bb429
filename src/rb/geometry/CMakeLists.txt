rb_module(NAME geometry
  SOURCES patch.cpp camera.cpp
  DEPS rb_core)
