# Benchmarks of the light module: rays per second (Google Benchmark) and the
# error-versus-time comparison with the path tracer (a plain program writing CSV).
add_executable(light_bench light_bench.cpp)
target_link_libraries(light_bench PRIVATE rb_light rb_scene benchmark::benchmark rb_warnings)

add_executable(light_vs_path light_vs_path.cpp)
target_link_libraries(light_vs_path PRIVATE rb_light rb_path_tracer rb_scene rb_image TBB::tbb rb_warnings)
