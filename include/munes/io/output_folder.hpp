#pragma once
#include <optional>
#include <string>

namespace munes::io {

/// Creates a folder (and parents) and checks a file can be written in it;
/// InputError naming the folder otherwise.
void ensure_writable_folder(const std::string& path);

/// An output folder written whole or not at all. Its files are written in a
/// hidden staging folder beside it (`.<name>.part-XXXXXX`, on the same file
/// system), which commit() renames to `path`; when `path` already exists,
/// commit() moves each staged file over its namesake there (folders merged)
/// and leaves the folder's other files as they are. Destroyed uncommitted
/// (an error, an interrupt), it removes the staging folder and the parent
/// folders it created: a failed run leaves nothing behind, and an earlier
/// run's files in `path` untouched.
class StagedFolder {
 public:
  /// InputError naming `path` when it is a file, or when it or its parent
  /// cannot be written.
  explicit StagedFolder(std::string path);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// The staging folder, where the files go until commit().
  const std::string& dir() const { return staging_; }
  /// Where `inside` (a path within `path`, or `path` itself) is staged;
  /// nullopt when it lies outside `path`.
  std::optional<std::string> staged(const std::string& inside) const;
  /// InputError naming a staged file that cannot replace its namesake in
  /// `path` (a file over a folder or the reverse). Call it on each folder of
  /// a run before committing any.
  void check() const;
  /// check(), then puts the staged files in place.
  void commit();

 private:
  void discard() noexcept;  // the staging folder and the parents made for it

  std::string path_;     ///< as the user gave it, for messages
  std::string target_;   ///< absolute, symbolic links resolved
  std::string staging_;  ///< empty once committed
  std::string created_;  ///< the outermost parent folder made here, if any
};

}  // namespace munes::io
