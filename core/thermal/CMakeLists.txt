# vti_thermal: Fieldscale (the 8-bit matching stream) and NUC/freeze detection.
vti_add_library(vti_thermal SOURCES fieldscale.cpp freeze_detector.cpp column_pattern.cpp
  DEPS vti_common ${OpenCV_LIBS})
target_include_directories(vti_thermal PUBLIC ${OpenCV_INCLUDE_DIRS})
