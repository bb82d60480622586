#pragma once
// Keeps freed heap memory in the process for reuse by the next matrix product.
//
// Eigen allocates the packing buffers of every matrix product above 128 KiB on the heap and frees
// them afterwards. With glibc's default thresholds the freed block at the top of the heap is given
// back to the kernel (or was mmap'ed to begin with) and is page-faulted in again by the next
// product: measured ~1000 page faults per SAC update at 256x256 / batch 256, which made the update
// 3.5x slower (docs/sac.md, "Speed"). This raises glibc's M_MMAP_THRESHOLD to 32 MiB and
// M_TRIM_THRESHOLD to 128 MiB, once per process; the cost is that up to 128 MiB of freed heap
// stays mapped. The SacAgent constructor calls it; other allocators (tcmalloc, jemalloc) ignore it.
namespace mtrf::sac {

// Idempotent and thread-safe. Returns true when the thresholds are in effect (glibc only).
bool retain_freed_heap_memory();

}  // namespace mtrf::sac
