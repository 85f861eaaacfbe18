// OutputDirectory: outputs appear at the final path only on Commit(), replace a
// previous run's outputs there, and vanish when the run never commits.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "lib/io/output_dir.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void Write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Every test works in its own empty scratch directory.
class OutputDirectoryTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("shotdyn_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  /// Names in the scratch directory, so stray staging or backup directories show up.
  [[nodiscard]] std::size_t EntriesInRoot() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(root_), fs::directory_iterator()));
  }

  fs::path root_;
};

TEST_F(OutputDirectoryTest, CommitMovesTheFilesToTheFinalPath) {
  const fs::path final_path = root_ / "run";
  {
    OutputDirectory out(final_path);
    EXPECT_TRUE(fs::is_directory(out.staging_path()));
    EXPECT_EQ(out.staging_path().parent_path(), root_);
    Write(out.Path("history.csv"), "t\n0\n");
    Write(out.Path("snapshots/t0.csv"), "x\n1\n");
    EXPECT_FALSE(fs::exists(final_path));  // nothing visible before Commit()
    out.Commit();
    EXPECT_TRUE(out.committed());
  }
  EXPECT_EQ(Slurp(final_path / "history.csv"), "t\n0\n");
  EXPECT_EQ(Slurp(final_path / "snapshots" / "t0.csv"), "x\n1\n");
  EXPECT_EQ(EntriesInRoot(), 1U);  // no staging directory left behind
}

TEST_F(OutputDirectoryTest, CommitReplacesAPreviousOutputDirectory) {
  const fs::path final_path = root_ / "run";
  fs::create_directories(final_path);
  Write(final_path / "old.csv", "old\n");
  Write(final_path / "history.csv", "previous\n");
  {
    OutputDirectory out(final_path);
    Write(out.Path("history.csv"), "new\n");
    out.Commit();
  }
  EXPECT_EQ(Slurp(final_path / "history.csv"), "new\n");
  EXPECT_FALSE(fs::exists(final_path / "old.csv"));  // replaced, not merged
  EXPECT_EQ(EntriesInRoot(), 1U);                    // the moved-aside old copy is deleted
}

TEST_F(OutputDirectoryTest, WithoutCommitNothingIsLeft) {
  const fs::path final_path = root_ / "run";
  {
    OutputDirectory out(final_path);
    Write(out.Path("history.csv"), "partial\n");
  }
  EXPECT_FALSE(fs::exists(final_path));
  EXPECT_EQ(EntriesInRoot(), 0U);
}

TEST_F(OutputDirectoryTest, FailedRunLeavesThePreviousOutputUntouched) {
  const fs::path final_path = root_ / "run";
  fs::create_directories(final_path);
  Write(final_path / "history.csv", "previous\n");
  EXPECT_THROW(
      {
        OutputDirectory out(final_path);
        Write(out.Path("history.csv"), "half-writ");
        throw std::runtime_error("solver failed");
      },
      std::runtime_error);
  EXPECT_EQ(Slurp(final_path / "history.csv"), "previous\n");
  EXPECT_EQ(EntriesInRoot(), 1U);
}

TEST_F(OutputDirectoryTest, MovedFromObjectDoesNotRemoveTheStagingDirectory) {
  const fs::path final_path = root_ / "run";
  OutputDirectory first(final_path);
  Write(first.Path("a.txt"), "a");
  OutputDirectory second(std::move(first));
  EXPECT_TRUE(fs::exists(second.Path("a.txt")));
  second.Commit();
  EXPECT_EQ(Slurp(final_path / "a.txt"), "a");
}

TEST_F(OutputDirectoryTest, TrailingSeparatorNamesTheSameDirectory) {
  OutputDirectory out((root_ / "run").string() + "/");
  EXPECT_EQ(out.final_path(), root_ / "run");
  EXPECT_EQ(out.staging_path().parent_path(), root_);
  out.Commit();
  EXPECT_TRUE(fs::is_directory(root_ / "run"));
}

TEST_F(OutputDirectoryTest, CreatesMissingParentDirectories) {
  OutputDirectory out(root_ / "a" / "b" / "run");
  out.Commit();
  EXPECT_TRUE(fs::is_directory(root_ / "a" / "b" / "run"));
}

TEST_F(OutputDirectoryTest, RefusesToReplaceAFile) {
  Write(root_ / "run", "not a directory");
  EXPECT_THROW(OutputDirectory(root_ / "run"), std::runtime_error);
  EXPECT_EQ(Slurp(root_ / "run"), "not a directory");
}

TEST_F(OutputDirectoryTest, PathRejectsNamesOutsideTheDirectory) {
  OutputDirectory out(root_ / "run");
  EXPECT_THROW((void)out.Path(""), std::invalid_argument);
  EXPECT_THROW((void)out.Path("/etc/passwd"), std::invalid_argument);
  EXPECT_THROW((void)out.Path("../escape.csv"), std::invalid_argument);
  EXPECT_THROW((void)out.Path("a/../../escape.csv"), std::invalid_argument);
  out.Commit();
  EXPECT_THROW((void)out.Path("late.csv"), std::logic_error);
  EXPECT_THROW(out.Commit(), std::logic_error);
}

TEST_F(OutputDirectoryTest, WriteTextFileAtomicallyReplacesTheFileAndLeavesNoTemporary) {
  const fs::path file = root_ / "summary.json";
  WriteTextFileAtomically(file, "{\"a\": 1}\n");
  EXPECT_EQ(Slurp(file), "{\"a\": 1}\n");
  WriteTextFileAtomically(file, "{}");
  EXPECT_EQ(Slurp(file), "{}");
  EXPECT_EQ(EntriesInRoot(), 1U);
}

TEST_F(OutputDirectoryTest, WriteTextFileAtomicallyFailsIntoAMissingDirectory) {
  EXPECT_THROW(WriteTextFileAtomically(root_ / "missing" / "f.txt", "x"), std::runtime_error);
  EXPECT_EQ(EntriesInRoot(), 0U);
}

}  // namespace
}  // namespace shotdyn
