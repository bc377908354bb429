# Fuzzing the scene readers (docs/reliability.md). The corpus replay test is
# part of the normal suite; the libFuzzer programs need clang (RB_FUZZ=ON,
# scripts/build.sh fuzz).
add_library(rb_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(rb_fuzz_targets PUBLIC rb_scene PRIVATE rb_warnings)
target_include_directories(rb_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

if(RB_FUZZ)
  foreach(t json obj ply bpt gltf pbrt)
    add_executable(fuzz_${t} fuzz_main.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE RB_FUZZ_TARGET="${t}")
    target_link_libraries(fuzz_${t} PRIVATE rb_fuzz_targets rb_warnings)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(RB_BUILD_TESTS)
  add_executable(fuzz_corpus_tests corpus_test.cpp)
  target_link_libraries(fuzz_corpus_tests PRIVATE rb_fuzz_targets rb_test_main rb_warnings)
  target_compile_definitions(fuzz_corpus_tests PRIVATE RB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(fuzz_corpus_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
