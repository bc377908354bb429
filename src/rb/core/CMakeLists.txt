rb_module(NAME core
  SOURCES error.cpp atomic_file.cpp parameters.cpp state_archive.cpp
  DEPS nlohmann_json::nlohmann_json
  TESTS core_test.cpp parameters_test.cpp state_archive_test.cpp)
