vti_add_library(vti_bench SOURCES process.cpp job_plan.cpp runner.cpp sequence_cache.cpp bench.cpp evaluate_job.cpp landscapes.cpp maps.cpp
  DEPS vti_common vti_config vti_eval)
