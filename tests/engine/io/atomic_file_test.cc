#include "engine/io/atomic_file.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

int CountEntries(const fs::path& folder) {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++count;
  return count;
}

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  TestFolder folder;
  const fs::path file = folder / "sub/dir/out.txt";
  WriteFileAtomically(file, std::string("first"));
  EXPECT_EQ(ReadFileToString(file), "first");
  WriteFileAtomically(file, std::vector<unsigned char>{'2', 'n', 'd'});
  EXPECT_EQ(ReadFileToString(file), "2nd");
  EXPECT_EQ(CountEntries(file.parent_path()), 1);
}

TEST(AtomicFile, FailedWriteLeavesTheTargetAsItWas) {
  TestFolder folder;
  const fs::path file = folder / "keep.txt";
  WriteFileAtomically(file, std::string("original"));
  EXPECT_THROW(WriteAtomicallyWith(file,
                                   [](const fs::path& temporary) {
                                     std::ofstream(temporary) << "partial";
                                     throw IoError("simulated failure");
                                   }),
               IoError);
  EXPECT_EQ(ReadFileToString(file), "original");
  // A writer that produces no file is an error too.
  EXPECT_THROW(WriteAtomicallyWith(file, [](const fs::path&) {}), IoError);
  EXPECT_EQ(ReadFileToString(file), "original");
  EXPECT_EQ(CountEntries(folder.path()), 1);
  EXPECT_THROW(ReadFileToString(folder / "missing.txt"), IoError);
}

TEST(AtomicFile, TemporaryNameKeepsTheExtension) {
  TestFolder folder;
  const fs::path file = folder / "image.png";
  fs::path seen;
  WriteAtomicallyWith(file, [&](const fs::path& temporary) {
    seen = temporary;
    std::ofstream(temporary) << "x";
  });
  EXPECT_EQ(seen.extension(), ".png");
  EXPECT_EQ(seen.parent_path(), file.parent_path());
  EXPECT_NE(seen, file);
  EXPECT_EQ(ReadFileToString(file), "x");
}

TEST(AtomicDirectory, CommitReplacesAndUncommittedIsRemoved) {
  TestFolder folder;
  const fs::path target = folder / "map";
  {
    AtomicDirectory out(target);
    EXPECT_TRUE(fs::is_directory(out.staging()));
    EXPECT_NE(out.staging().filename().string().find("map.partial-"), std::string::npos);
    WriteFileAtomically(out.staging() / "a.txt", std::string("one"));
    EXPECT_FALSE(fs::exists(target));
    out.Commit();
    EXPECT_THROW(out.Commit(), IoError);
  }
  EXPECT_EQ(ReadFileToString(target / "a.txt"), "one");
  {
    // A job that fails half way: the previous output stays and the staging folder goes.
    AtomicDirectory out(target);
    WriteFileAtomically(out.staging() / "b.txt", std::string("two"));
  }
  EXPECT_EQ(ReadFileToString(target / "a.txt"), "one");
  EXPECT_FALSE(fs::exists(target / "b.txt"));
  EXPECT_EQ(CountEntries(folder.path()), 1);
  {
    AtomicDirectory out(target);
    WriteFileAtomically(out.staging() / "c.txt", std::string("three"));
    AtomicDirectory moved = std::move(out);
    moved.Commit();
  }
  EXPECT_FALSE(fs::exists(target / "a.txt"));
  EXPECT_EQ(ReadFileToString(target / "c.txt"), "three");
  EXPECT_EQ(CountEntries(folder.path()), 1);
}

}  // namespace
}  // namespace viewseq
