file(GLOB VTI_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_io SOURCES ${VTI_IO_SOURCES}
  DEPS vti_common vti_geometry yaml-cpp ${OpenCV_LIBS} PkgConfig::OPENEXR PkgConfig::LIBDEFLATE)
target_include_directories(vti_io PUBLIC ${OpenCV_INCLUDE_DIRS})
