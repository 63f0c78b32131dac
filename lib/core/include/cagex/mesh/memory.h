// Process-wide memory policy for runs on large meshes.
#pragma once

#include <cstddef>

namespace cagex {

// Serve large allocations from transparent huge pages (Linux, glibc; a no-op
// elsewhere or when CAGEX_NO_HUGE_PAGES is set). Every stage allocates fresh
// matrices of megabytes (coordinates, factorisations, frames), and each first
// touch of a 4 KiB page costs a page fault: about 15 us on this project's
// virtual machines, which made the faults a third of a horse run and more
// than the coordinates themselves on the elephant. With 2 MiB pages there are
// 512x fewer faults.
//
// How: glibc is told to serve every block from its main heap (no per-block
// mmap, no trimming), a reserve of reserve_bytes of that heap is set up, and
// the reserve is advised MADV_HUGEPAGE (the kernel's "madvise" THP mode, the
// Debian default). Memory freed later stays in the process for reuse instead
// of going back to the system until exit, so the resident size is the run's
// high-water mark. Call once, first thing in main(); returns whether the
// advice was accepted. Always false in an AddressSanitizer build (its
// allocator replaces glibc's malloc, which mallopt tunes).
bool prefer_huge_pages(std::size_t reserve_bytes = std::size_t(512) << 20);

}  // namespace cagex
