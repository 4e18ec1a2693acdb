# Lie groups, camera models, stereo rectification (its remap maps are cv::Mat), triangulation.
file(GLOB VTI_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_geometry SOURCES ${VTI_GEOMETRY_SOURCES} DEPS vti_common Eigen3::Eigen ${OpenCV_LIBS})
target_include_directories(vti_geometry PUBLIC ${OpenCV_INCLUDE_DIRS})
