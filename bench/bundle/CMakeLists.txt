# Ray-bundle iteration: ms per phase and iterations/s (DESIGN §6 "keep measured numbers").
add_executable(bench_bundle bench_bundle.cpp)
target_link_libraries(bench_bundle PRIVATE rb_bundle benchmark::benchmark rb_warnings)
