# Image pyramids, intensity normalisation, undistortion, pixel selection and the photometric
# Ceres cost functions.
vti_add_library(vti_photometric
  SOURCES image_pyramid.cpp intensity.cpp undistorter.cpp pixel_selector.cpp photometric_cost.cpp
  DEPS vti_common vti_geometry Ceres::ceres ${OpenCV_LIBS})
target_include_directories(vti_photometric PUBLIC ${OpenCV_INCLUDE_DIRS})
