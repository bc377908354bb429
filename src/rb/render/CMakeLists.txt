rb_module(NAME render
  SOURCES settings.cpp progress.cpp render_loop.cpp iteration_scheme.cpp interrupt.cpp checkpoint.cpp
    display_server.cpp
  DEPS rb_image rb_core
  TESTS render_test.cpp display_server_test.cpp checkpoint_test.cpp)
