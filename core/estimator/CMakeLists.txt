# The Estimator facade, its sliding window and run_sequence (the `vti run` library).
vti_add_library(vti_estimator
  SOURCES rig.cpp window.cpp window_mono.cpp health.cpp estimator.cpp estimator_mono.cpp frame_prefetcher.cpp
    run_sequence.cpp
  DEPS vti_frontend vti_backend vti_init vti_imu vti_photometric vti_thermal vti_io vti_config vti_common Ceres::ceres)
