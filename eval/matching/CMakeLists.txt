# vti_eval_matching: the matcher against ground truth: `vti match-eval`, prior scoring, the GT in
# the rectified pair, the registered LLVIP pairs and windowed mutual information (bench_matcher).
vti_add_library(vti_eval_matching
  SOURCES match_eval.cpp prior_scoring.cpp shared_region.cpp rectified_gt.cpp registered_pair_eval.cpp mutual_information.cpp
  DEPS vti_matching vti_eval vti_io vti_geometry vti_config vti_common ${OpenCV_LIBS})
