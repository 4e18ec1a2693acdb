# The Estimator facade, its stages (frontend, backend, initializer), the sliding window and
# run_sequence (the `vti run` library).
vti_add_library(vti_estimator
  SOURCES camera_stream.cpp imu_buffer.cpp window.cpp window_mono.cpp window_export.cpp health.cpp backend.cpp
    backend_points.cpp backend_export.cpp init_chain.cpp immature_tracer.cpp frontend.cpp initializer.cpp initializer_mono.cpp
    initializer_priors.cpp estimator.cpp frame_prefetcher.cpp srw_weighting.cpp prior_service.cpp prior_injection.cpp
    backend_priors.cpp
    run_sequence.cpp
  DEPS vti_frontend vti_backend vti_init vti_imu vti_photometric vti_srw vti_matching vti_thermal vti_io vti_config vti_common
    Ceres::ceres)
