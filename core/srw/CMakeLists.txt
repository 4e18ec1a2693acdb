# vti_srw: the Spectral Reliability Weight (point weight xi, frame weight HNR) and its pictures.
vti_add_library(vti_srw SOURCES ewg.cpp flat_mask.cpp hnr.cpp noise.cpp srw.cpp srw_render.cpp
  DEPS vti_common ${OpenCV_LIBS})
target_include_directories(vti_srw PUBLIC ${OpenCV_INCLUDE_DIRS})
# sqrt in the Sobel loop vectorises only without errno semantics (its argument is never negative).
target_compile_options(vti_srw PRIVATE -fno-math-errno)
# The clamp-then-truncate quantiser vectorises only when GCC may assume FP traps are off (it
# would otherwise keep the conversion behind the clamp's branch). Results are unchanged.
set_source_files_properties(flat_mask.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

add_executable(bench_srw bench_srw.cpp)
target_link_libraries(bench_srw PRIVATE vti_srw)
