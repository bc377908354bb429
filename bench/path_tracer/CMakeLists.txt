# Throughput of the reference path tracer (rays/s, samples/s) on the Cornell box.
add_executable(bench_path_tracer bench_path_tracer.cpp)
target_link_libraries(bench_path_tracer PRIVATE rb_path_tracer benchmark::benchmark rb_warnings)
