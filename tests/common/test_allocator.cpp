#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "core/common/allocator.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace vti {
namespace {

#if defined(__GLIBC__)
// After the tuning a frame-sized block comes from the heap, not from its own mmap (which would
// cost a munmap and fresh page faults on every frame).
TEST(Allocator, FrameSizedBlocksStayOnTheHeap) {
  keep_freed_memory_in_process();
  const size_t bytes = 640 * 512 * 3 * sizeof(float);
  const size_t mapped_before = mallinfo2().hblkhd;
  void* p = std::malloc(bytes);
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, bytes);
  const size_t mapped_during = mallinfo2().hblkhd;
  std::free(p);
  EXPECT_EQ(mapped_during, mapped_before);
}
#endif

}  // namespace
}  // namespace vti
