vti_add_gtest(test_io
  SOURCES test_asl.cpp test_kalibr.cpp test_image_io.cpp test_dataset.cpp test_tum.cpp test_euroc_rectify.cpp
  DEPS vti_io)
