# Encoders stay PRIVATE: only this module sees OpenEXR, libpng and stb headers.
# stb_image (PNG and Radiance HDR reading) is Debian's libstb-dev: a header and
# a shared library that holds the implementation.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
rb_module(NAME image
  SOURCES film.cpp image_sum.cpp image_io.cpp image_compare.cpp exr_io.cpp png_io.cpp stb_io.cpp provenance.cpp
  DEPS rb_core
  PRIVATE_DEPS OpenEXR::OpenEXR PNG::PNG TBB::tbb ${STB_LIBRARY}
  TESTS image_io_test.cpp image_compare_test.cpp provenance_test.cpp image_merge_test.cpp
  TEST_DEPS OpenEXR::OpenEXR PNG::PNG)
target_include_directories(rb_image SYSTEM PRIVATE ${STB_INCLUDE_DIR})
