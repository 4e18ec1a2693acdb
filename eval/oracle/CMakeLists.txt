# vti_oracle: the estimator's measurement models evaluated at a sequence's ground truth (`vti oracle`).
vti_add_library(vti_oracle
  SOURCES oracle.cpp
  DEPS vti_estimator vti_frontend vti_backend vti_imu vti_photometric vti_thermal vti_io vti_common)
