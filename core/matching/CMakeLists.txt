# vti_matching: Matcher interface + registry, async worker, the CPU cross-spectral matcher and
# triangulation to labelled priors/seeds. Its ground-truth evaluation lives in eval/matching.
vti_add_library(vti_matching
  SOURCES types.hpp stereo_rectifier.cpp dense_descriptor.cpp prepared_image.cpp candidate_search.cpp set_gates.cpp
          both_sides.cpp cpu_matcher.cpp matcher_registry.cpp builtin_matchers.cpp triangulation.cpp async_matcher.cpp
          matching_options.cpp request_images.cpp
  DEPS vti_common vti_config vti_geometry vti_io vti_thermal ${OpenCV_LIBS} Threads::Threads)
target_include_directories(vti_matching PUBLIC ${OpenCV_INCLUDE_DIRS})
