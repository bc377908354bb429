rb_module(NAME render
  SOURCES settings.cpp progress.cpp render_loop.cpp iteration_scheme.cpp interrupt.cpp checkpoint.cpp
    display_server.cpp ranks.cpp merge.cpp
  DEPS rb_image rb_sampling rb_core
  TESTS render_test.cpp display_server_test.cpp merge_test.cpp checkpoint_test.cpp)
# MPI stays behind ranks.cpp: nothing else sees its header.
if(RB_MPI)
  target_link_libraries(rb_render PRIVATE MPI::MPI_CXX)
  set_source_files_properties(ranks.cpp PROPERTIES COMPILE_DEFINITIONS RB_HAVE_MPI)
endif()
