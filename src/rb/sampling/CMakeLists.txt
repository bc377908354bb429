rb_module(NAME sampling
  SOURCES warp.cpp c_rand.cpp drand48.cpp halton.cpp hammersley.cpp halton_cp.cpp
          pi_frac.cpp sobol_owen.cpp epoch_strata.cpp sequence_registry.cpp
  DEPS rb_core
  TESTS warp_test.cpp sequences_test.cpp streams_test.cpp)
target_include_directories(rb_sampling PUBLIC ${PCG_INCLUDE_DIR})
