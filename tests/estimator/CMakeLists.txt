vti_add_gtest(test_estimator SOURCES test_config_and_init.cpp test_health.cpp test_frame_prefetcher.cpp
  test_visual_bootstrap.cpp test_camera_stream.cpp test_initializer.cpp test_window.cpp test_window_export.cpp
  test_cross_window.cpp test_srw_weighting.cpp test_init_chain.cpp
  DEPS vti_estimator vti_config vti_init)
if(TARGET vti_sequences)
  vti_add_gtest(test_estimator_e2e SOURCES test_end_to_end.cpp DEPS vti_estimator vti_oracle vti_sequences vti_io vti_config
    TIMEOUT 600)
endif()
