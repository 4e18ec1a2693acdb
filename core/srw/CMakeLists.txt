# vti_srw: the Spectral Reliability Weight (point weight xi, frame weight HNR) and its pictures.
vti_add_library(vti_srw SOURCES ewg.cpp flat_mask.cpp hnr.cpp noise.cpp srw.cpp srw_render.cpp
  DEPS vti_common ${OpenCV_LIBS})
target_include_directories(vti_srw PUBLIC ${OpenCV_INCLUDE_DIRS})
# sqrt in the Sobel loop vectorises only without errno semantics (its argument is never negative).
# The branch-free selects (the quantiser's clamp-then-truncate, xi's masks) vectorise only when
# GCC may assume FP traps are off; nothing here reads FP exception flags, and values are unchanged.
target_compile_options(vti_srw PRIVATE -fno-math-errno -fno-trapping-math)

add_executable(bench_srw bench_srw.cpp)
target_link_libraries(bench_srw PRIVATE vti_srw)
