vti_add_gtest(test_imu SOURCES test_preintegration.cpp test_interpolation.cpp test_euroc_preintegration.cpp
  test_gravity_alignment.cpp test_imu_initializer.cpp DEPS vti_imu vti_io)
