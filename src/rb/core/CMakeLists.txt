# projectVersion() (version.h) is project(VERSION), written in at configure time.
configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
rb_module(NAME core
  SOURCES error.cpp atomic_file.cpp stop_signals.cpp parameters.cpp state_archive.cpp memory.cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  DEPS nlohmann_json::nlohmann_json
  TESTS core_test.cpp packed_rgb_test.cpp parameters_test.cpp state_archive_test.cpp)
