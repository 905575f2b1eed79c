#include "engine/io/atomic_file.h"

#include <atomic>
#include <fstream>
#include <thread>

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

// ExistingTarget::kKeep (the package writer without --force): a new file is written, an
// existing one is never replaced, not even one that appears while the file is written.
TEST(AtomicFile, KeepModeNeverReplacesAnExistingTarget) {
  TestFolder folder;
  const fs::path file = folder / "out.vsroute";
  const auto write = [](const std::string& text) {
    return [text](const fs::path& temporary) { std::ofstream(temporary) << text; };
  };
  WriteAtomicallyWith(file, write("first"), ExistingTarget::kKeep);
  EXPECT_EQ(ReadFileToString(file), "first");
  try {
    WriteAtomicallyWith(file, write("second"), ExistingTarget::kKeep);
    ADD_FAILURE() << "an existing file was replaced";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("file exists"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileToString(file), "first");
  const fs::path racing = folder / "racing.vsroute";
  EXPECT_THROW(WriteAtomicallyWith(
                   racing,
                   [&](const fs::path& temporary) {
                     std::ofstream(temporary) << "mine";
                     std::ofstream(racing) << "theirs";  // another writer got there first
                   },
                   ExistingTarget::kKeep),
               IoError);
  EXPECT_EQ(ReadFileToString(racing), "theirs");
  EXPECT_EQ(CountEntries(folder.path()), 2);  // no temporary file left
  WriteAtomicallyWith(file, write("third"));  // kReplace
  EXPECT_EQ(ReadFileToString(file), "third");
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

TEST(AtomicDirectory, TheTargetIsNeverMissingWhileBeingReplaced) {
  // The previous output is exchanged with the staged one in one step: a reader (or a kill)
  // at any moment finds a complete folder at the target, never none.
  TestFolder folder;
  const fs::path target = folder / "map";
  {
    AtomicDirectory first(target);
    WriteFileAtomically(first.staging() / "a.txt", std::string("0"));
    first.Commit();
  }
  std::atomic<bool> done{false};
  std::atomic<int> missing{0}, looks{0};
  std::thread watcher([&] {
    while (!done.load()) {
      std::error_code error;
      if (!fs::exists(target / "a.txt", error)) missing.fetch_add(1);
      looks.fetch_add(1);
    }
  });
  for (int i = 1; i <= 400; ++i) {
    AtomicDirectory out(target);
    WriteFileAtomically(out.staging() / "a.txt", std::to_string(i));
    out.Commit();
  }
  done = true;
  watcher.join();
  EXPECT_GT(looks.load(), 0);
  EXPECT_EQ(missing.load(), 0);
  EXPECT_EQ(ReadFileToString(target / "a.txt"), "400");
  EXPECT_EQ(CountEntries(folder.path()), 1);
}

TEST(AtomicDirectory, CommitReplacesAFileInOneStep) {
  TestFolder folder;
  const fs::path target = folder / "out";
  WriteFileAtomically(target, std::string("a file"));
  AtomicDirectory out(target);
  WriteFileAtomically(out.staging() / "a.txt", std::string("x"));
  out.Commit();
  EXPECT_EQ(ReadFileToString(target / "a.txt"), "x");
  EXPECT_EQ(CountEntries(folder.path()), 1);
}

TEST(AtomicDirectory, PutsBackAPreviousOutputLeftAsideByAnInterruptedReplacement) {
  // A kill between "move the old one aside" and "move the new one in" (an older viewseq, or a
  // file system without RENAME_EXCHANGE) left no target, only `.old-*` and `.partial-*`.
  TestFolder folder;
  const fs::path target = folder / "map";
  fs::create_directories(folder / "map.old-0123456789abcdef");
  WriteFileAtomically(folder / "map.old-0123456789abcdef" / "a.txt", std::string("kept"));
  fs::create_directories(folder / "map.partial-fedcba9876543210");
  {
    AtomicDirectory out(target);  // a failed job: nothing committed
    EXPECT_EQ(ReadFileToString(target / "a.txt"), "kept");
  }
  EXPECT_EQ(ReadFileToString(target / "a.txt"), "kept");
  EXPECT_FALSE(fs::exists(folder / "map.old-0123456789abcdef"));
  // With the target present nothing is touched.
  EXPECT_FALSE(RecoverLeftOverOutput(target).has_value());
}

}  // namespace
}  // namespace viewseq
