# Encoders stay PRIVATE: only this module sees OpenEXR and libpng headers.
rb_module(NAME image
  SOURCES film.cpp image_sum.cpp image_io.cpp exr_io.cpp png_io.cpp
  DEPS rb_core
  PRIVATE_DEPS OpenEXR::OpenEXR PNG::PNG TBB::tbb
  TESTS image_io_test.cpp
  TEST_DEPS OpenEXR::OpenEXR PNG::PNG)
