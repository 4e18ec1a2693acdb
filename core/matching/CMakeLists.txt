# vti_matching: Matcher interface + registry, async worker, CPU cross-spectral matcher,
# triangulation to labelled priors/seeds, and the match evaluation behind `vti match-eval`.
vti_add_library(vti_matching
  SOURCES types.hpp stereo_rectifier.cpp dense_descriptor.cpp cpu_matcher.cpp matcher_registry.cpp
          builtin_matchers.cpp triangulation.cpp async_matcher.cpp registered_pair_eval.cpp
          matching_options.cpp prior_scoring.cpp shared_region.cpp sgm_guide.cpp match_eval.cpp
          rectified_gt.cpp mutual_information.cpp request_images.cpp
  DEPS vti_common vti_config vti_geometry vti_io vti_thermal vti_eval ${OpenCV_LIBS} Threads::Threads)
target_include_directories(vti_matching PUBLIC ${OpenCV_INCLUDE_DIRS})

# Figures for README.md (LLVIP accuracy, one-core latency, candidates against the GT); built into build/bin.
add_executable(bench_matcher bench_matcher.cpp bench_support.cpp bench_gates.cpp)
target_link_libraries(bench_matcher PRIVATE vti_matching CLI11::CLI11)
