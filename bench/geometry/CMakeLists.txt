# Embree queries one ray at a time against batches (RayCaster's streams), on
# the sphere-flake's camera rays and shadow rays.
add_executable(bench_ray_caster bench_ray_caster.cpp)
target_link_libraries(bench_ray_caster PRIVATE rb_scene benchmark::benchmark rb_warnings)
