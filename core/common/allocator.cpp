#include "core/common/allocator.hpp"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace vti {

void keep_freed_memory_in_process() {
#if defined(__GLIBC__)
  // 32 MiB is the largest mmap threshold glibc accepts on 64-bit; a full-resolution frame set's
  // largest block (a 640x512 (I, gx, gy) float gradient image, 3.9 MiB) is well below it.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  // Setting the trim threshold alone switches off glibc's dynamic mmap threshold, so every block
  // above 128 KiB would be mmapped again: hence both together.
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

}  // namespace vti
