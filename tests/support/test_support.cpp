#include "test_support.h"

#include <atomic>
#include <cstdlib>
#include <random>

namespace cagex::test {

std::filesystem::path shared_data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  std::filesystem::path p = env && *env ? std::filesystem::path(env) : std::filesystem::path();
  if (p.empty() || !std::filesystem::is_directory(p)) return {};
  return p;
}

std::filesystem::path source_dir() {
  const char* env = std::getenv("CAGEX_SOURCE_DIR");
  return env ? std::filesystem::path(env) : std::filesystem::current_path();
}

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          (tag + "-" + std::to_string(rd()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace cagex::test
