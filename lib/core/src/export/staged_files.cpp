// Exports written beside their destination, then renamed into place.
#include "cagex/export/staged_files.h"

#include <unistd.h>

#include <atomic>
#include <system_error>

#include "cagex/mesh/error.h"

namespace cagex {

namespace fs = std::filesystem;

namespace {
std::atomic<int> g_staging_count{0};
}

StagedFiles::StagedFiles(const fs::path& destination, Where where, const std::string& tag)
    : destination_(fs::absolute(destination).lexically_normal()) {
  if (destination_.filename().empty()) destination_ = destination_.parent_path();
  const std::string suffix =
      ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_staging_count++);
  std::error_code ec;
  const fs::path parent = destination_.parent_path();
  if (where == Where::Inside || parent.empty() || parent == destination_) {
    if (!fs::exists(destination_, ec)) {
      fs::create_directories(destination_, ec);
      created_destination_ = fs::is_directory(destination_, ec);
    }
    staging_ = destination_ / ("." + tag + suffix);
  } else {
    staging_ = parent / ("." + destination_.filename().string() + suffix);
  }
  fs::remove_all(staging_, ec);
  ec.clear();
  fs::create_directories(staging_, ec);
  if (ec || !fs::is_directory(staging_))
    throw Error(ErrorKind::IoError, destination_.string() + ": cannot create a temporary folder " +
                                        (where == Where::Inside ? "in it" : "beside it") + " (" +
                                        (ec ? ec.message() : std::string("not a folder")) + ")");
}

StagedFiles::~StagedFiles() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (!committed_ && created_destination_) fs::remove(destination_, ec);  // only when empty
}

fs::path StagedFiles::path(const std::string& name) const { return staging_ / name; }

std::vector<fs::path> StagedFiles::commit(const std::vector<std::string>& names) {
  std::error_code ec;
  for (const std::string& name : names)
    if (!fs::is_regular_file(staging_ / name, ec))
      throw Error(ErrorKind::IoError, (destination_ / name).string() + ": was not written");
  fs::create_directories(destination_, ec);
  if (!fs::is_directory(destination_))
    throw Error(ErrorKind::IoError, destination_.string() + ": cannot create the folder");
  committed_ = true;
  std::vector<fs::path> out;
  for (const std::string& name : names) {
    out.push_back(destination_ / name);
    fs::rename(staging_ / name, out.back(), ec);
    if (ec)
      throw Error(ErrorKind::IoError,
                  out.back().string() + ": cannot move it into place: " + ec.message());
  }
  return out;
}

}  // namespace cagex
