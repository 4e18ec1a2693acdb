# Evaluation (issue 4): evo-exact association, alignment, APE/RPE, run-folder evaluation,
# paper-style tables and plots.
if(NOT TARGET fmt::fmt)
  find_package(fmt REQUIRED)
endif()
vti_add_library(vti_eval
  SOURCES stats.cpp trajectory_data.cpp association.cpp alignment.cpp metrics.cpp evaluate.cpp run_status.cpp run_eval.cpp
    groups.cpp seeds.cpp results.cpp cells.cpp tables.cpp paper_results.cpp landscape_results.cpp claims.cpp plot.cpp figures.cpp report.cpp
  DEPS vti_common vti_config vti_geometry vti_io fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(vti_eval PUBLIC ${OpenCV_INCLUDE_DIRS})

# Other owners' sub-folders plug in after the library so they can link vti_eval.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/landscape/CMakeLists.txt)
  add_subdirectory(landscape)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
add_subdirectory(matching)
add_subdirectory(oracle)
add_subdirectory(map)
add_subdirectory(calib)
