#include "rendezvous/io/output_folder.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/io/run_output.hpp"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() / ("rendezvous_output_folder_" + std::to_string(::getpid()) + "_" +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    target_ = (root_ / "out").string();
  }
  void TearDown() override { fs::remove_all(root_); }
  void touch(const fs::path& p, const std::string& text = "x") {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  std::string refusal(bool force = false) const {
    return output_folder_refusal(target_, OutputKind::kRun, force);
  }

  fs::path root_;
  std::string target_;
};

TEST_F(OutputFolderTest, PublishReplacesTheEarlierContentAsAWhole) {
  touch(fs::path(target_) / "summary.json", "old");
  touch(fs::path(target_) / "report.html", "old report");
  touch(fs::path(target_) / "figures" / "trajectories.png", "old");
  {
    OutputFolder f(target_, OutputKind::kRun, false);
    EXPECT_EQ(f.staging(), staging_path(target_, ".partial-" + std::to_string(::getpid())));
    touch(fs::path(f.staging()) / "summary.json", "new");
    EXPECT_EQ(std::ifstream(fs::path(target_) / "report.html").good(), true);  // untouched so far
    f.publish();
    EXPECT_TRUE(f.staging().empty());
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(root_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"out"});  // no staging or old folder left
  names.clear();
  for (const auto& e : fs::directory_iterator(target_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"summary.json"});
}

TEST_F(OutputFolderTest, AnUnpublishedFolderIsDeletedAndTheTargetKept) {
  touch(fs::path(target_) / "summary.json", "old");
  std::string staging;
  {
    OutputFolder f(target_, OutputKind::kRun, false);
    staging = f.staging();
    touch(fs::path(staging) / "robots.csv", "half");
  }
  EXPECT_FALSE(fs::exists(staging));
  std::ifstream in(fs::path(target_) / "summary.json");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
}

TEST_F(OutputFolderTest, RefusesAFolderThatIsNotAnEarlierOutputUnlessForced) {
  EXPECT_EQ(refusal(), "");  // missing
  fs::create_directories(target_);
  EXPECT_EQ(refusal(), "");  // empty
  touch(fs::path(target_) / "notes.txt");
  EXPECT_EQ(refusal(), "'" + target_ +
                           "' is not empty and is not an earlier run's output (it "
                           "holds 'notes.txt'); choose another --out, or pass --force to replace it "
                           "and everything in it");
  EXPECT_EQ(refusal(true), "");
  EXPECT_THROW(OutputFolder(target_, OutputKind::kRun, false), OutputError);
  // A run's files without its summary.json are not a run's output either.
  fs::remove(fs::path(target_) / "notes.txt");
  touch(fs::path(target_) / "robots.csv");
  EXPECT_NE(refusal(), "");
  touch(fs::path(target_) / "summary.json");
  EXPECT_EQ(refusal(), "");
  EXPECT_TRUE(is_output_of(target_, OutputKind::kRun));
  EXPECT_FALSE(is_output_of(target_, OutputKind::kSweep));
  EXPECT_EQ(output_folder_refusal(target_, OutputKind::kSweep, false),
            "'" + target_ +
                "' is not empty and is not an earlier sweep's output (it holds a "
                "run's output); choose another --out, or pass --force to replace it and everything "
                "in it");
}

TEST_F(OutputFolderTest, ARunWithItsMcapLogIsAnEarlierRunsOutput) {
  // `rendezvous run --mcap` writes run.mcap beside the CSV files: rerunning into that
  // folder replaces it as any earlier run's output.
  for (const char* name : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml", "run.mcap"})
    touch(fs::path(target_) / name);
  EXPECT_TRUE(is_output_of(target_, OutputKind::kRun));
  EXPECT_EQ(refusal(), "");
}

TEST_F(OutputFolderTest, TheRefusalNamesTheEntryThatIsNoRunsFile) {
  // A run's files beside one stranger: the message names the stranger, not the
  // alphabetically first file.
  touch(fs::path(target_) / "robots.csv");
  touch(fs::path(target_) / "summary.json");
  touch(fs::path(target_) / "zz_notes.txt");
  EXPECT_EQ(refusal(), "'" + target_ +
                           "' is not empty and is not an earlier run's output (it "
                           "holds 'zz_notes.txt'); choose another --out, or pass --force to replace it "
                           "and everything in it");
}

TEST_F(OutputFolderTest, NeverReplacesAFolderThatContainsTheWorkingDirectory) {
  touch(fs::path(target_) / "sub" / "file");
  const fs::path cwd = fs::current_path();
  fs::current_path(fs::path(target_) / "sub");
  const std::string why = refusal(true);
  fs::current_path(cwd);
  EXPECT_EQ(why, "'" + target_ +
                     "' contains the working directory, so it is never replaced; "
                     "choose another --out");
}

TEST_F(OutputFolderTest, AStagingFolderOfADeadProcessIsDeleted) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);  // its pid is now free
  const fs::path stale = staging_path(target_, ".partial-" + std::to_string(child));
  const fs::path live = staging_path(target_, ".partial-1");  // init: alive
  touch(stale / "summary.json");
  touch(live / "summary.json");
  OutputFolder f(target_, OutputKind::kRun, false);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

}  // namespace
}  // namespace rendezvous
