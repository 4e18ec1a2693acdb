vti_add_library(vti_config SOURCES config.cpp DEPS vti_common)
