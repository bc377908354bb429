# The sequence convergence experiment (SK98 §6.1, Figure 7) and its SVG plot.
rb_module(NAME experiments
  SOURCES convergence.cpp svg_plot.cpp
  DEPS rb_render rb_image rb_sampling rb_core
  TESTS convergence_test.cpp svg_plot_test.cpp)
