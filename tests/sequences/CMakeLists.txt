vti_add_gtest(test_sequences
  SOURCES test_trajectory.cpp test_render.cpp test_output.cpp test_figures.cpp test_effects.cpp test_perturb.cpp
  DEPS vti_sequences vti_io
  TIMEOUT 300)
