#pragma once
// Process-wide heap tuning for streaming image work.
//
// glibc serves blocks above its mmap threshold (128 KiB at start, raised only as blocks are freed)
// with a fresh mmap, and returns the top of the heap to the kernel past its trim threshold. Every
// 640x512 float image is such a block, so each frame's pyramids cost mmap/munmap calls and a page
// fault per 4 KiB on first touch, and those serialise with the window thread's own on the process's
// memory-map lock, which on two cores stalls real-time preprocessing by tens of milliseconds.
// Freed memory stays in the process (the peak RSS is unchanged: the working set is recycled).

namespace vti {

/// Keeps large blocks on the heap and freed memory in the process. Call once at program start,
/// before any threads are started. A no-op where the C library is not glibc.
void keep_freed_memory_in_process();

}  // namespace vti
