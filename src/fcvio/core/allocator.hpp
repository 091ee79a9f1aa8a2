#pragma once
// Process-wide malloc settings for programs that run the image front-end.
//
// glibc serves every allocation above M_MMAP_THRESHOLD (128 KiB at start)
// with its own mmap and gives it back on free, so a front-end that builds
// image pyramids, masks and eigenvalue images for every 1242x375 frame pays
// page faults on every buffer, every frame. glibc raises the threshold by
// itself only after it has freed a larger mmapped chunk, which made the same
// binary 4x faster after an unrelated benchmark had run first. Measured on
// KITTI 0005 (fcvio run, quiet machine): KLT front-end 27.1 -> 7.4 ms a
// frame, end to end 32 -> 85 fps; SIFT 39.8 -> 27.0 ms. Programs call this
// once at start; the library itself never changes process state.

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fcvio {

inline void keepLargeBuffersInTheHeap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);   // buffers up to 64 MiB come from the heap...
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);  // ...and freed memory stays for the next frame
#endif
}

}  // namespace fcvio
