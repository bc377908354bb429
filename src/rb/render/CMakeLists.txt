rb_module(NAME render
  SOURCES settings.cpp progress.cpp render_loop.cpp iteration_scheme.cpp interrupt.cpp
    display_server.cpp
  DEPS rb_image rb_core
  TESTS render_test.cpp display_server_test.cpp)
