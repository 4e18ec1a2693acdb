vti_add_library(vti_common
  SOURCES error.cpp log.cpp latency_stats.cpp time.cpp progress.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
