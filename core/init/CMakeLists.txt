# Initialisation state machine (stereo and mono paths) and the monocular visual bootstrap.
vti_add_library(vti_init SOURCES init_state_machine.cpp visual_bootstrap.cpp
  DEPS vti_common vti_geometry fmt::fmt ${OpenCV_LIBS})
