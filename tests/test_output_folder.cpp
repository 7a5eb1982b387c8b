// An output folder written whole or not at all (munes::io::StagedFolder).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"
#include "munes/io/output_folder.hpp"
#include "support/scratch_dir.hpp"

namespace fs = std::filesystem;
using munes::InputError;
using munes::io::StagedFolder;

namespace {

const fs::path& work_dir() { return munes::test::scratch_dir("test_output_folder"); }

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Only the committed folder is left beside where it was staged.
bool alone(const fs::path& folder) {
  return std::distance(fs::directory_iterator(folder.parent_path()), fs::directory_iterator()) == 1;
}

}  // namespace

TEST(StagedFolder, UncommittedLeavesNothingNotEvenTheParentsItMade) {
  const fs::path out = work_dir() / "a" / "b" / "out";
  {
    StagedFolder folder(out.string());
    EXPECT_EQ(fs::path(folder.dir()).parent_path(), out.parent_path());
    EXPECT_FALSE(fs::exists(out));
    write(fs::path(folder.dir()) / "run.bag", "half");
    write(fs::path(folder.dir()) / "truth" / "map.pcd", "half");
  }
  EXPECT_FALSE(fs::exists(work_dir() / "a"));
  EXPECT_TRUE(fs::is_empty(work_dir()));
}

TEST(StagedFolder, CommittedIsRenamedWhole) {
  const fs::path out = work_dir() / "whole";
  {
    StagedFolder folder(out.string() + "/");
    write(fs::path(folder.dir()) / "run.bag", "new");
    ASSERT_EQ(folder.staged((out / "truth").string()), folder.dir() + "/truth");
    EXPECT_EQ(folder.staged(out.string()), folder.dir());
    EXPECT_EQ(folder.staged((work_dir() / "elsewhere").string()), std::nullopt);
    EXPECT_EQ(folder.staged((out / ".." / "wholesale").string()), std::nullopt);
    write(*folder.staged((out / "truth" / "map.pcd").string()), "map");
    folder.commit();
  }
  EXPECT_EQ(read(out / "run.bag"), "new");
  EXPECT_EQ(read(out / "truth" / "map.pcd"), "map");
  EXPECT_TRUE(alone(out));
  fs::remove_all(out);
}

// Committed over an earlier run: its files of the same names are replaced,
// the others (a map made from it, notes) kept, folders merged.
TEST(StagedFolder, CommittedOverAFolderReplacesItsNamesakesAndKeepsTheRest) {
  const fs::path out = work_dir() / "earlier";
  write(out / "run.bag", "old");
  write(out / "notes.txt", "mine");
  write(out / "truth" / "map.pcd", "old map");
  write(out / "truth" / "mine.txt", "mine too");
  {
    StagedFolder folder(out.string());
    write(fs::path(folder.dir()) / "run.bag", "new");
    write(fs::path(folder.dir()) / "truth" / "map.pcd", "new map");
    EXPECT_EQ(read(out / "run.bag"), "old") << "nothing moves before commit()";
    folder.commit();
  }
  EXPECT_EQ(read(out / "run.bag"), "new");
  EXPECT_EQ(read(out / "notes.txt"), "mine");
  EXPECT_EQ(read(out / "truth" / "map.pcd"), "new map");
  EXPECT_EQ(read(out / "truth" / "mine.txt"), "mine too");
  EXPECT_TRUE(alone(out));
  fs::remove_all(out);
}

// A file where a folder is staged, or the reverse: said before anything moves.
TEST(StagedFolder, ANamesakeOfTheOtherKindIsRefusedBeforeAnythingMoves) {
  const fs::path out = work_dir() / "clash";
  write(out / "run.bag", "old");
  fs::create_directories(out / "map.pcd");
  StagedFolder folder(out.string());
  write(fs::path(folder.dir()) / "run.bag", "new");
  write(fs::path(folder.dir()) / "map.pcd", "new");
  try {
    folder.commit();
    FAIL() << "committed over a folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("map.pcd': a folder of that name is there"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read(out / "run.bag"), "old");
  fs::remove_all(out);
}

TEST(StagedFolder, AFileOrAnUnwritablePlaceIsAnInputErrorAtOnce) {
  write(work_dir() / "file", "x");
  EXPECT_THROW(StagedFolder((work_dir() / "file").string()), InputError);
  EXPECT_THROW(StagedFolder((work_dir() / "file" / "below").string()), InputError);
  EXPECT_THROW(StagedFolder("/proc/munes_cannot"), InputError);
  EXPECT_THROW(StagedFolder(""), InputError);
  EXPECT_THROW(StagedFolder("/"), InputError);
  fs::remove(work_dir() / "file");
}
