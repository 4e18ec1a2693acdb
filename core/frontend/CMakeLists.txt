# Coarse-to-fine direct tracking, epipolar depth search (stereo and immature points), keyframe policy.
vti_add_library(vti_frontend
  SOURCES coarse_tracker.cpp epipolar_search.cpp immature_point.cpp
  DEPS vti_photometric vti_geometry vti_common)
