# Ray-bundle iteration: ms per phase and iterations/s (docs/performance.md).
add_executable(bench_bundle bench_bundle.cpp)
target_link_libraries(bench_bundle PRIVATE rb_bundle benchmark::benchmark rb_warnings)
# Error against wall time with and without shadow-ray direct light (docs/data/direct_light.csv).
add_executable(bench_direct_light direct_light_error.cpp)
target_link_libraries(bench_direct_light PRIVATE rb_bundle rb_path_tracer rb_image rb_warnings)
# Writing and reading a checkpoint of the default Cornell box and of 100k patches (docs/performance.md).
add_executable(bench_checkpoint bench_checkpoint.cpp)
target_link_libraries(bench_checkpoint PRIVATE rb_bundle benchmark::benchmark rb_warnings)
