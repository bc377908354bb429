rb_module(NAME core
  SOURCES error.cpp atomic_file.cpp
  TESTS core_test.cpp)
