// A campaign run into its directory through the library (what bench --campaign, merge, replay,
// tetherplan-mpi and the Python module call): shards merged give the bytes of one run, a run
// interrupted mid-file resumes to them, a directory of another campaign is refused, a recorded
// flight replays to its row; and the built-in paper suite as a library call.
#include "tetherplan/campaign/campaign_directory.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tetherplan/campaign/paper_suite.hpp"
#include "tetherplan/model/error.hpp"

namespace tetherplan::campaign {
namespace {

namespace fs = std::filesystem;

const char* kSmall = R"({
  "name": "dir", "seed": 5, "trials": 3,
  "paths": [{"name": "leg", "corners": [[1.5, 1.0, -1.0], [1.5, 1.2, 1.0]]},
            {"name": "climb", "corners": [[2.0, 1.0, 0.0], [2.0, 2.0, 1.0], [1.0, 2.5, 1.5]]}],
  "controllers": ["velocity", "position"],
  "spacings": ["uniform:0.5"],
  "plants": [{"name": "default"}, {"name": "dyn", "model": "dynamic"}]
})";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class CampaignDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tetherplan-dir-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    c_ = ParseCampaignJson(kSmall, "small.json", "");
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string Dir(const std::string& name) const { return (root_ / name).string(); }
  DirectoryResult Run(const std::string& dir, const std::string& shard = "", bool resume = false) const {
    DirectoryRun run;
    run.dir = dir;
    run.shard = shard;
    run.resume = resume;
    return RunCampaignDirectory(c_, run);
  }
  fs::path root_;
  Campaign c_;
};

const char* kOutputs[] = {"campaign.json", "manifest.json", "flights.csv", "summary.json", "summary.md",
                          "error_by_controller.svg"};

TEST_F(CampaignDirectory, ShardsMergeToTheBytesOfOneRun) {
  const DirectoryResult whole = Run(Dir("whole"));
  EXPECT_EQ(whole.flights, c_.Flights());
  EXPECT_EQ(whole.summary_markdown, Read(Dir("whole") + "/summary.md"));
  EXPECT_EQ(Run(Dir("s0"), "0/2").flights + Run(Dir("s1"), "1/2").flights, c_.Flights());
  EXPECT_NE(Read(Dir("s0") + "/flights.csv"), Read(Dir("whole") + "/flights.csv"));
  const DirectoryResult merged = MergeCampaignShards({Dir("s1"), Dir("s0")}, Dir("merged"));
  EXPECT_EQ(merged.flights, c_.Flights());
  for (const char* f : kOutputs) EXPECT_EQ(Read(Dir("merged") + "/" + f), Read(Dir("whole") + "/" + f)) << f;
  // One shard alone is not the campaign; the same shard twice holds its flights twice.
  EXPECT_THROW(MergeCampaignShards({Dir("s0")}, Dir("bad")), Error);
  EXPECT_THROW(MergeCampaignShards({Dir("s0"), Dir("s0"), Dir("s1")}, Dir("bad")), Error);
  EXPECT_FALSE(fs::exists(Dir("bad") + "/flights.csv"));
}

TEST_F(CampaignDirectory, AnInterruptedRunResumesToTheSameBytes) {
  Run(Dir("whole"));
  const std::string csv = Read(Dir("whole") + "/flights.csv");
  // What an interrupted run leaves: its manifest, and five rows and a line cut short.
  fs::create_directories(Dir("cut"));
  fs::copy_file(Dir("whole") + "/manifest.json", Dir("cut") + "/manifest.json");
  std::string partial;
  std::size_t at = csv.find('\n') + 1;  // past the header
  for (int k = 0; k < 5; ++k) {
    const std::size_t end = csv.find('\n', at) + 1;
    partial += csv.substr(at, end - at);
    at = end;
  }
  partial += csv.substr(at, 12);
  std::ofstream(Dir("cut") + "/flights.partial.csv", std::ios::binary) << partial;
  const DirectoryResult r = Run(Dir("cut"), "", true);
  EXPECT_EQ(r.resumed, 5);
  EXPECT_FALSE(r.already_finished);
  for (const char* f : kOutputs) EXPECT_EQ(Read(Dir("cut") + "/" + f), Read(Dir("whole") + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(Dir("cut") + "/flights.partial.csv"));
  // Resumed again, a finished run flies nothing and writes the same bytes.
  const DirectoryResult again = Run(Dir("cut"), "", true);
  EXPECT_TRUE(again.already_finished);
  EXPECT_EQ(Read(Dir("cut") + "/flights.csv"), csv);
}

TEST_F(CampaignDirectory, ResumeRefusesAnotherSlicesDirectory) {
  Run(Dir("s0"), "0/2");
  try {
    Run(Dir("s0"), "1/2", true);
    ADD_FAILURE() << "resumed another shard's directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Run(Dir("x"), "2/2"), Error);  // K outside [0, N)
}

TEST_F(CampaignDirectory, ARecordedFlightReplaysToItsRow) {
  Run(Dir("whole"));
  const RecordedReplay r = ReplayRecordedFlight(Dir("whole") + "/flights.csv", 7);
  EXPECT_EQ(r.row.flight, 7);
  EXPECT_EQ(r.replayed.row, r.row.line);
  EXPECT_TRUE(r.replayed.planned);
  EXPECT_FALSE(r.replayed.record.samples.empty());
  try {
    ReplayRecordedFlight(Dir("whole") + "/flights.csv", c_.Flights());
    ADD_FAILURE() << "replayed a flight the file does not hold";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
}

TEST(PaperSuite, IsALibraryCallWithItsFiguresAndTheSameBytesTwice) {
  SuiteOptions o;
  o.trials = 1;
  o.seed = 2;
  const SuiteReport a = RunPaperSuite(o), b = RunPaperSuite(o);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(a.json, b.json);
  EXPECT_EQ(a.markdown, b.markdown);
  ASSERT_EQ(a.files.size(), b.files.size());
  bool accuracy = false;
  for (const SuiteFile& f : a.files) accuracy = accuracy || f.name == "accuracy_path1.svg";
  EXPECT_TRUE(accuracy);
  EXPECT_NE(a.markdown.find("# tetherplan bench --suite paper"), std::string::npos);
  o.trials = 0;
  EXPECT_THROW(RunPaperSuite(o), Error);
}

}  // namespace
}  // namespace tetherplan::campaign
