# Parameter-block conventions, IMU/prior cost functions and marginalisation for the Ceres window.
file(GLOB VTI_BACKEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_backend SOURCES ${VTI_BACKEND_SOURCES} DEPS vti_imu vti_geometry vti_common Ceres::ceres)
