# IMU preintegration, interpolation at image stamps, gravity alignment, mono IMU initialiser.
file(GLOB VTI_IMU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_imu SOURCES ${VTI_IMU_SOURCES} DEPS vti_common vti_geometry Eigen3::Eigen)
