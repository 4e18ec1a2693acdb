vti_add_gtest(test_photometric SOURCES test_photometric_cost.cpp test_image_ops.cpp
  DEPS vti_photometric vti_io)
