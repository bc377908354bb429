# BSDFs: Lambert, Phong, GGX conductor and dielectric, with albedo tables.
rb_module(NAME bsdf
  SOURCES albedo_table.cpp conductor.cpp conductor_presets.cpp dielectric.cpp
          lambert.cpp microfacet.cpp phong.cpp
  DEPS rb_core rb_sampling
  TESTS chi2.cpp quadrature.cpp test_cases.cpp
        albedo_table_test.cpp chi2_test.cpp fresnel_test.cpp microfacet_test.cpp materials_test.cpp
        reciprocity_test.cpp energy_test.cpp sampling_test.cpp)
# eval() is the bundle method's inner loop: without errno semantics GCC can
# vectorize sqrt (the per-channel conductor Fresnel) and drop the NaN branch.
target_compile_options(rb_bsdf PRIVATE -fno-math-errno)
