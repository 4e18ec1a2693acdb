vti_add_gtest(test_geometry
  SOURCES test_lie.cpp test_camera.cpp test_rectify.cpp test_triangulate.cpp
  DEPS vti_geometry vti_config)
