# vti_sequences: the synthetic sequence generator (issue 3).
find_package(TBB REQUIRED)  # the frame pipeline (OpenCV's parallel_for_ runs on TBB too)
file(GLOB VTI_SEQUENCES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_sequences SOURCES ${VTI_SEQUENCES_SOURCES}
  DEPS vti_common vti_config vti_geometry vti_io ${OpenCV_LIBS} nlohmann_json::nlohmann_json TBB::tbb)
target_include_directories(vti_sequences PUBLIC ${OpenCV_INCLUDE_DIRS})

# Generation-speed bench (prints figures; never a timed test).
add_executable(bench_generate tools/bench_generate.cpp)
target_link_libraries(bench_generate PRIVATE vti_sequences)
