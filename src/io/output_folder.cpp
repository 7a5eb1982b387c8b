#include "munes/io/output_folder.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"

namespace munes::io {
namespace fs = std::filesystem;

void ensure_writable_folder(const std::string& path) {
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw InputError("output folder '" + path + "' is a file");
  fs::create_directories(path, ec);
  if (ec) throw InputError("cannot create output folder '" + path + "': " + ec.message());
  const fs::path probe = fs::path(path) / ".munes-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw InputError("output folder '" + path + "' is not writable");
  }
  fs::remove(probe, ec);
}

namespace {

// Walks the staged folder `from` against the folder `to`. With `move` false,
// throws where an entry cannot replace its namesake; with `move` true, moves
// each entry over it, into the folders that are in both.
void merge(const fs::path& from, const fs::path& to, bool move) {
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const fs::path target = to / e.path().filename();
    std::error_code ec;
    const fs::file_status there = fs::status(target, ec);
    const bool folder = e.is_directory();
    if (folder && fs::is_directory(there)) {
      merge(e.path(), target, move);
    } else if (!move) {
      if (fs::is_directory(there) || (folder && fs::exists(there)))
        throw InputError("cannot write '" + target.string() + "': a " +
                         (folder ? "file" : "folder") + " of that name is there");
    } else {
      fs::rename(e.path(), target, ec);
      if (ec) throw InputError("cannot write '" + target.string() + "': " + ec.message());
    }
  }
}

}  // namespace

StagedFolder::StagedFolder(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  fs::path target;
  if (!path_.empty()) target = fs::weakly_canonical(fs::absolute(path_), ec).lexically_normal();
  if (path_.empty() || ec) throw InputError("output folder '" + path_ + "' is not a valid path");
  if (!target.has_filename()) target = target.parent_path();  // a trailing '/'
  if (target == target.root_path()) throw InputError("output folder '" + path_ + "' is a root");
  target_ = target.string();
  if (fs::exists(target, ec)) {
    ensure_writable_folder(target_);  // a file, or read-only: said before any work
  } else {
    fs::path outermost;  // the first missing parent, removed again on failure
    for (fs::path p = target.parent_path(); !fs::exists(p, ec); p = p.parent_path()) outermost = p;
    fs::create_directories(target.parent_path(), ec);
    created_ = outermost.string();
    if (ec) {
      discard();
      throw InputError("cannot create output folder '" + path_ + "': " + ec.message());
    }
  }
  // A new folder of its own (made with the umask's permissions, as the
  // folder itself would be), hidden beside the folder.
  std::string hidden(".");  // appended, not "." + name: gcc 12 warns falsely (-Wrestrict)
  hidden += target.filename().string();
  hidden += ".part-" + std::to_string(::getpid()) + "-";
  for (int n = 0; staging_.empty(); ++n) {
    const fs::path p = target.parent_path() / (hidden + std::to_string(n));
    if (fs::create_directory(p, ec)) {
      staging_ = p.string();
    } else if (ec || n == 1000) {
      const std::string why = ec ? ec.message() : "no free name";
      discard();
      throw InputError("cannot create output folder '" + path_ + "': " + why);
    }
  }
}

StagedFolder::~StagedFolder() { discard(); }

void StagedFolder::discard() noexcept {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  staging_.clear();
  if (created_.empty()) return;
  // The parents made for this folder, deepest first, while they are empty.
  for (fs::path p = fs::path(target_).parent_path();; p = p.parent_path()) {
    if (!fs::is_directory(p, ec) || !fs::is_empty(p, ec) || !fs::remove(p, ec)) break;
    if (p == created_) break;
  }
  created_.clear();
}

std::optional<std::string> StagedFolder::staged(const std::string& inside) const {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(inside), ec).lexically_normal();
  if (ec || inside.empty()) return std::nullopt;
  if (!p.has_filename()) p = p.parent_path();
  const fs::path rel = p.lexically_relative(target_);
  if (rel.empty() || *rel.begin() == "..") return std::nullopt;
  return rel == "." ? staging_ : (fs::path(staging_) / rel).string();
}

void StagedFolder::check() const {
  std::error_code ec;
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec))
    throw InputError("output folder '" + path_ + "' is a file");
  if (fs::is_directory(target_, ec)) merge(staging_, target_, false);
}

void StagedFolder::commit() {
  check();
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    fs::rename(staging_, target_, ec);
    if (ec && !fs::is_directory(target_))
      throw InputError("cannot write output folder '" + path_ + "': " + ec.message());
  }
  if (fs::exists(staging_, ec)) {  // a folder there (or made meanwhile): the files go into it
    check();
    merge(staging_, target_, true);
    fs::remove_all(staging_, ec);
  }
  staging_.clear();
  created_.clear();
}

}  // namespace munes::io
