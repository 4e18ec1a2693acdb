# vti_landscape: photometric residual landscapes over a yaw perturbation (issue 5, Fig. 8).
vti_add_library(vti_landscape
  SOURCES landscape.cpp landscape_output.cpp landscape_dataset.cpp synthetic_pair.cpp
  DEPS vti_srw vti_photometric vti_io vti_config vti_geometry vti_common ${OpenCV_LIBS})
target_include_directories(vti_landscape PUBLIC ${OpenCV_INCLUDE_DIRS})
