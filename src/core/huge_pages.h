// A hint that a large buffer about to be filled be backed by transparent huge pages (Linux
// madvise MADV_HUGEPAGE; nothing elsewhere). Filling tens of MB of fresh memory otherwise takes
// one page fault per 4 kB, which on a virtual machine costs more than the filling itself.
#pragma once
#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fab {

// Only buffers of at least 4 MB are advised (smaller ones share pages with the heap).
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes < (std::size_t(4) << 20)) return;
    const std::uintptr_t page = 4096, p = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t begin = (p + page - 1) & ~(page - 1), end = (p + bytes) & ~(page - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)data, (void)bytes;
#endif
}

}  // namespace fab
