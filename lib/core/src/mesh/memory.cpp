// See cagex/mesh/memory.h.
#include "cagex/mesh/memory.h"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

// AddressSanitizer (GCC defines __SANITIZE_ADDRESS__, clang has the feature).
#if defined(__SANITIZE_ADDRESS__)
#define CAGEX_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CAGEX_ADDRESS_SANITIZER 1
#endif
#endif
#ifndef CAGEX_ADDRESS_SANITIZER
#define CAGEX_ADDRESS_SANITIZER 0
#endif

namespace cagex {

bool prefer_huge_pages(std::size_t reserve_bytes) {
#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_HUGEPAGE) && !CAGEX_ADDRESS_SANITIZER
  if (std::getenv("CAGEX_NO_HUGE_PAGES")) return false;
  // Large blocks from the heap (brk) instead of one mmap each, and never trim
  // the heap's top: the advised reserve stays mapped and is reused.
  constexpr int kOneGiB = 1 << 30;
  if (!mallopt(M_MMAP_THRESHOLD, kOneGiB) || !mallopt(M_TRIM_THRESHOLD, kOneGiB)) return false;
  // Grow the heap by the reserve (virtual only: malloc does not touch the
  // block's pages), advise the whole 2 MiB blocks inside it, and give the
  // block back to the allocator, where it stays as free heap.
  char* block = static_cast<char*>(std::malloc(reserve_bytes));
  if (!block) return false;
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (first + reserve_bytes) & ~(kHuge - 1);
  const bool ok = end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
  std::free(block);
  return ok;
#else
  (void)reserve_bytes;
  return false;
#endif
}

}  // namespace cagex
