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
  // Where the hidden staging folder goes (always on the destination's file
  // system, so that commit renames):
  //   Inside: in destination, "<destination>/.<tag>.tmp-<pid>-<n>", for
  //     files added to a folder (a glTF, a video: the user's folder is
  //     writable, its parent need not be);
  //   Beside: next to destination, "<parent>/.<name>.tmp-<pid>-<n>", for a
  //     folder made whole (a mesh sequence: nothing of it appears before
  //     commit).
  enum class Where { Inside, Beside };
  // destination: the folder the files end up in. Throws Error(IoError)
  // naming it when the staging folder cannot be made.
  StagedFiles(const std::filesystem::path& destination, Where where,
              const std::string& tag = "export");
  // Not committed: the staging folder and whatever is in it are removed,
  // and so is a destination folder this object created (when still empty).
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
  bool created_destination_ = false, committed_ = false;
};

}  // namespace cagex
