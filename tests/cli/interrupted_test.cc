// Defect 2 of issue 18 on the command line: `viewseq simulate` killed (SIGKILL) while it
// writes the folder that replaces an existing dataset leaves that dataset whole, exactly as it
// was; only a `<folder>.partial-*` staging folder is left beside it, and the next run works.
#include <chrono>
#include <csignal>
#include <thread>

#include <gtest/gtest.h>

#include "engine/io/dataset_io.h"
#include "tests/cli/cli_fixture.h"

namespace viewseq::cli_test {
namespace {

using CliInterrupted = CliFixture;

// The staging folders `<target>.partial-*` beside `target`.
std::vector<fs::path> StagingFolders(const fs::path& target) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(target.parent_path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(target.filename().string() + ".partial-", 0) == 0) found.push_back(entry.path());
  }
  return found;
}

// The number of files below `folder` (0 when it is gone).
int FileCount(const fs::path& folder) {
  std::error_code error;
  int count = 0;
  for (fs::recursive_directory_iterator it(folder, error), end; !error && it != end;
       it.increment(error)) {
    if (it->is_regular_file(error)) ++count;
  }
  return count;
}

TEST_F(CliInterrupted, AKilledReplacementLeavesThePreviousDatasetWhole) {
  const std::string before = Snapshot(dataset());
  std::vector<std::string> words = {VIEWSEQ_CLI_PATH, "simulate", "--out",     dataset().string(),
                                    "--width",        "64",       "--height",  "32",
                                    "--frames",       "400",      "--no-depth"};
  if (const char* other = std::getenv("VIEWSEQ_CLI"); other && *other) words[0] = other;
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, (root_ / "stderr.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Kill it once the staging folder holds a few frames: the new dataset is half written.
  bool killed = false;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    const std::vector<fs::path> staging = StagingFolders(dataset());
    if (!staging.empty() && FileCount(staging.front()) >= 8) {
      ::kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(killed) << "simulate ended before it could be killed: "
                      << ReadAll(root_ / "stderr.txt");
  EXPECT_TRUE(WIFSIGNALED(status));
  // The previous dataset, byte for byte, and readable; only the staging folder beside it.
  EXPECT_EQ(Snapshot(dataset()), before);
  EXPECT_EQ(ReadDataset(dataset()).frames.size(), 3u);
  EXPECT_EQ(StagingFolders(dataset()).size(), 1u);
  for (const auto& entry : fs::directory_iterator(root_)) {
    EXPECT_EQ(entry.path().filename().string().find(".old-"), std::string::npos) << entry.path();
  }
  // The next run replaces it.
  const RunResult r = Run({"simulate", "--out", dataset().string(), "--width", "16", "--height",
                           "8", "--frames", "2", "--no-depth", "--no-shadows", "--no-labels"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadDataset(dataset()).frames.size(), 2u);
}

}  // namespace
}  // namespace viewseq::cli_test
