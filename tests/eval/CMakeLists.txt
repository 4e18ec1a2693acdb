vti_add_gtest(test_eval
  SOURCES test_stats.cpp test_association.cpp test_golden.cpp test_alignment.cpp test_metrics.cpp
          test_bad_input.cpp test_run_eval.cpp test_tables.cpp test_plot.cpp test_cli.cpp test_run_status.cpp
          test_paper_layout.cpp test_claims.cpp
  DEPS vti_eval vti_io)
