vti_add_gtest(test_bench_runner SOURCES test_runner.cpp test_job_plan.cpp test_landscapes.cpp DEPS vti_bench)
