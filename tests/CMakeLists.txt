# End-to-end tests of the raybundle binary: exit codes, one-line errors, no
# partial outputs, determinism across runs.
add_executable(cli_tests cli_test.cpp cli_memory_test.cpp cli_determinism_test.cpp merge_test.cpp)
target_link_libraries(cli_tests PRIVATE rb_image rb_test_main rb_warnings)
target_compile_definitions(cli_tests PRIVATE RB_CLI_PATH="$<TARGET_FILE:raybundle>"
  RB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests raybundle)
gtest_discover_tests(cli_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_subdirectory(scenes)

# The same under mpirun: one chain per rank (docs/cluster.md).
if(RB_MPI AND RB_BUILD_SLOW_TESTS)
  add_executable(mpi_tests mpi_test.cpp)
  target_link_libraries(mpi_tests PRIVATE rb_image rb_test_main rb_warnings)
  target_compile_definitions(mpi_tests PRIVATE RB_CLI_PATH="$<TARGET_FILE:raybundle>"
    RB_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_tests raybundle)
  # Under the sanitizers LeakSanitizer would report what Open MPI keeps after
  # MPI_Finalize (its components and buffers), not ours: our code takes the
  # same paths without mpirun in cli_tests, with leak detection on.
  set(mpi_environment "")
  if(RB_SANITIZE)
    set(mpi_environment ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  gtest_discover_tests(mpi_tests PROPERTIES LABELS mpi ${mpi_environment} DISCOVERY_TIMEOUT 60)
  add_dependencies(rb_slow_suite mpi_tests)
endif()
