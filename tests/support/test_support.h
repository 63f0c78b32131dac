// Helpers shared by the tests: where the shared meshes are, temporary folders.
#pragma once

#include <filesystem>
#include <string>

namespace cagex::test {

// ../shared/data (or $CAGEX_SHARED_DATA). Empty path when absent.
std::filesystem::path shared_data_dir();

// The repository's top folder ($CAGEX_SOURCE_DIR, set by ctest).
std::filesystem::path source_dir();

// A file below shared_data_dir(); when it is missing, the calling test is
// skipped with a message that names the missing path:
//   CAGEX_REQUIRE_SHARED(path, "sumner/horse/horse-reference.obj");
#define CAGEX_REQUIRE_SHARED(var, relative)                                          \
  const std::filesystem::path var = ::cagex::test::shared_data_dir() / (relative);   \
  if (::cagex::test::shared_data_dir().empty() || !std::filesystem::exists(var))     \
  GTEST_SKIP() << "shared test mesh not found: " << var.string()                     \
               << " (set CAGEX_SHARED_DATA or place ../shared/data beside the repo)"

// A fresh, empty temporary folder, removed when the object goes away.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "cagex");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace cagex::test
