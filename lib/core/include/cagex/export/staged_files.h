// Files written under temporary names beside their destination and moved
// into place only when all of them are complete, so that a failure, a
// cancel or a kill never leaves a half-written export (the glTF with its
// .bin, a video, a mesh sequence).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cagex {

class StagedFiles {
 public:
  // destination: the folder the files end up in (created by commit). The
  // staging folder is a hidden sibling of it ("<parent>/.<name>.tmp-<pid>-<n>",
  // or inside it when it has no parent), so that commit renames within one
  // file system.
  explicit StagedFiles(const std::filesystem::path& destination);
  // Not committed: the staging folder and whatever is in it are removed.
  ~StagedFiles();
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;

  // Where to write the file that will be destination/name.
  std::filesystem::path path(const std::string& name) const;
  const std::filesystem::path& destination() const { return destination_; }
  // Moves the named files (in this order) into the destination folder, each
  // by one rename over an older file of that name, and returns their final
  // paths. Throws Error(IoError) naming the file when one is missing or
  // cannot be moved.
  std::vector<std::filesystem::path> commit(const std::vector<std::string>& names);

 private:
  std::filesystem::path destination_, staging_;
};

}  // namespace cagex
