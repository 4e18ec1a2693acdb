# External-system adapters (issue 9): export, run, import for OKVIS2, OpenVINS, ORB-SLAM3,
# VINS-Fusion, DM-VIO and ROVTIO. One folder per system; shared pieces in common/.
file(GLOB VTI_BASELINES_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/okvis2/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/openvins/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/orbslam3/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vins_fusion/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dmvio/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rovtio/*.cpp)
vti_add_library(vti_baselines SOURCES ${VTI_BASELINES_SOURCES}
  DEPS vti_common vti_config vti_geometry vti_io nlohmann_json::nlohmann_json ${OpenCV_LIBS})
