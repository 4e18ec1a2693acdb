# The temperature-aware 3D map (issue 28): PCL filtering and clouds, OpenCV renders, scoring
# against the generator's truth (hence vti_sequences).
# PCL io brings VTK, whose MPI dependency is a C package.
enable_language(C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters kdtree search)
vti_add_library(vti_map SOURCES map_data.cpp cloud.cpp render.cpp score.cpp surface_truth.cpp map.cpp
  DEPS vti_common vti_config vti_geometry vti_io vti_eval vti_sequences fmt::fmt ${PCL_LIBRARIES} opencv_core opencv_imgproc)
target_include_directories(vti_map SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(vti_map PRIVATE ${PCL_DEFINITIONS})
