// prefer_huge_pages (cagex/mesh/memory.h): after it, a large block that is written
// is backed by transparent huge pages (AnonHugePages in /proc/self/smaps), and
// allocation still works as usual. Skips where the kernel offers no THP.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cagex/mesh/memory.h"

namespace {

std::string read_file(const char* path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Sum of AnonHugePages (kB) over the mappings of this process.
long anon_huge_kb() {
  std::istringstream in(read_file("/proc/self/smaps"));
  std::string line;
  long total = 0;
  while (std::getline(in, line))
    if (line.rfind("AnonHugePages:", 0) == 0) total += std::atol(line.c_str() + 14);
  return total;
}

TEST(Memory, LargeBlocksComeFromHugePages) {
  const std::string mode = read_file("/sys/kernel/mm/transparent_hugepage/enabled");
  if (mode.empty() || mode.find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages are not available on this kernel";
  unsetenv("CAGEX_NO_HUGE_PAGES");
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer build: its allocator replaces glibc's malloc";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "AddressSanitizer build: its allocator replaces glibc's malloc";
#endif
#endif
  ASSERT_TRUE(cagex::prefer_huge_pages(std::size_t(96) << 20));
  const long before = anon_huge_kb();
  // A 64 MiB matrix-sized block, written once as a stage would.
  const std::size_t n = std::size_t(8) << 20;
  std::vector<double> block(n, 1.0);
  const long after = anon_huge_kb();
  std::printf("AnonHugePages %ld kB -> %ld kB after a 64 MiB block\n", before, after);
  EXPECT_GE(after - before, 32 * 1024) << "at least half of the block on 2 MiB pages";
  // Ordinary allocation keeps working, also beyond the reserve.
  std::vector<char> big(std::size_t(128) << 20, 'x');
  EXPECT_EQ(big.back(), 'x');
  double sum = 0;
  for (std::size_t i = 0; i < n; i += 4096) sum += block[i];
  EXPECT_EQ(sum, static_cast<double>(n / 4096));
}

}  // namespace
