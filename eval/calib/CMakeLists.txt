# Cross-spectral rig calibration with a heated circle grid (issue 31): detection, the joint
# Ceres adjustment, the camchain and the epipolar report (docs/calibration.md).
vti_add_library(vti_calib
  SOURCES projection.cpp detect.cpp bias.cpp collect.cpp adjust.cpp report.cpp calibrate.cpp
  DEPS vti_common vti_config vti_geometry vti_io vti_thermal fmt::fmt Ceres::ceres
    opencv_core opencv_imgproc opencv_calib3d opencv_features2d nlohmann_json::nlohmann_json)
target_include_directories(vti_calib PUBLIC ${OpenCV_INCLUDE_DIRS})
