# Rectification and triangulation sources are added by the Foundation work (rectify.cpp, triangulate.cpp).
file(GLOB VTI_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_geometry SOURCES ${VTI_GEOMETRY_SOURCES} DEPS vti_common Eigen3::Eigen)
