vti_add_gtest(test_common SOURCES test_time.cpp test_latency.cpp test_allocator.cpp test_thread_priority.cpp test_bounded_queue.cpp DEPS vti_common)
