rb_module(NAME core
  SOURCES error.cpp atomic_file.cpp parameters.cpp memory.cpp
  DEPS nlohmann_json::nlohmann_json
  TESTS core_test.cpp parameters_test.cpp)
