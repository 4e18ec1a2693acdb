# Initialisation state machine (stereo and mono paths).
vti_add_library(vti_init SOURCES init_state_machine.cpp DEPS vti_common fmt::fmt)
