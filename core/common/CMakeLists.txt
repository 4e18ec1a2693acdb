vti_add_library(vti_common
  SOURCES allocator.cpp error.cpp log.cpp latency_stats.cpp time.cpp progress.cpp source_dir.cpp thread_priority.cpp run_status.cpp child_process.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
set_source_files_properties(source_dir.cpp PROPERTIES COMPILE_DEFINITIONS VTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
