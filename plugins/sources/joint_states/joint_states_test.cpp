// Tests of joint_states: sampling at the tick's stamp, row-by-row playback, and every kind of
// broken table as an error at its file and line.
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "plexus/sample_table.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sources {
namespace {

namespace fs = std::filesystem;
using plexus::testing::StageHarness;

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

using plexus::testing::error_of;

const char* kStamped =
    "# Baxter's left arm, 100 Hz\n"
    "stamp,left_s0,left_s1\n"
    "10.00,0.10,-0.40\n"
    "10.01,0.11,-0.41\n"
    "\n"
    "10.02,0.12,-0.42\n";

TEST(JointStates, AStampedFileIsSampledAtTheTicksStamp) {
  plexus::testing::ScratchDir dir;
  const fs::path file = write(dir.path(), "q.csv", kStamped);
  StageHarness s("joint_states", "{path: " + file.string() + ", max_dt: 0.006}");
  s.set_tick_stamp(10.012);
  s.run();
  auto q = s.output<plexus::JointState>("joints");
  EXPECT_EQ(q->names, (std::vector<std::string>{"left_s0", "left_s1"}));
  EXPECT_EQ(q->positions, (std::vector<double>{0.11, -0.41}));
  EXPECT_EQ(q->stamp, 10.01);
  EXPECT_EQ(s.stamp(), 10.01);
  s.set_tick_stamp(10.0151);  // nearer the third row
  s.run();
  EXPECT_EQ(s.output<plexus::JointState>("joints")->positions[0], 0.12);
  EXPECT_FALSE(s.ended());

  s.set_tick_stamp(10.03);  // 10 ms past the last row, beyond max_dt
  const std::string late = error_of([&] { s.run(); });
  EXPECT_NE(late.find("no sample within max_dt = 0.006 s of the tick's stamp 10.03 s: the "
                      "nearest is " + file.string() + ":6 (stamp 10.02"),
            std::string::npos) << late;
  s.set_tick_stamp(std::nullopt);
  const std::string unclocked = error_of([&] { s.run(); });
  EXPECT_NE(unclocked.find("has a stamp column, so it is sampled at each tick's stamp, but the "
                           "pipeline names no `clock:` source"),
            std::string::npos) << unclocked;
}

TEST(JointStates, AFileWithoutStampsPlaysOneRowPerFrameThenEnds) {
  plexus::testing::ScratchDir dir;
  const fs::path file = write(dir.path(), "q.csv", "right_e0,right_e1\n0.5,1.0\n0.6,1.1\n");
  StageHarness s("joint_states", "{path: " + file.string() + "}");
  s.run();
  EXPECT_EQ(s.output<plexus::JointState>("joints")->positions, (std::vector<double>{0.5, 1.0}));
  s.run();
  EXPECT_EQ(s.output<plexus::JointState>("joints")->positions, (std::vector<double>{0.6, 1.1}));
  EXPECT_FALSE(s.ended());
  s.run();
  EXPECT_TRUE(s.ended());
  EXPECT_FALSE(s.has_output("joints"));
}

TEST(JointStateFile, BrokenTablesAreErrorsAtTheirLine) {
  auto error_for = [](const std::string& text) {
    return error_of([&] { plexus::parse_sample_table(text, "q.csv", "joint"); });
  };
  const std::string header = "stamp,left_s0,left_s1\n";
  EXPECT_NE(error_for(header + "1,0.1,nan\n").find("q.csv:2: joint 'left_s1': nan is not a finite"),
            std::string::npos);
  EXPECT_NE(error_for(header + "1,0.1\n").find("q.csv:2: a row of 2 cells, but the header has 3 "
                                               "columns (joint 'left_s1' and after are missing)"),
            std::string::npos) << error_for(header + "1,0.1\n");
  EXPECT_NE(error_for(header + "1,0.1,abc\n").find("q.csv:2: joint 'left_s1': 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(error_for(header + "1,0.1,\n").find("q.csv:2: joint 'left_s1': '' is not a number"),
            std::string::npos) << error_for(header + "1,0.1,\n");
  EXPECT_NE(error_for(header + "2,0,0\n1,0,0\n").find("q.csv:3: stamp 1 does not increase"),
            std::string::npos);
  EXPECT_NE(error_for("stamp,a,a\n1,0,0\n").find("q.csv:1: joint 'a' is named twice"),
            std::string::npos);
  EXPECT_NE(error_for("stamp\n1\n").find("q.csv:1: the header names no joint"), std::string::npos);
  EXPECT_NE(error_for(header).find("q.csv: the header is followed by no sample"), std::string::npos);
  EXPECT_NE(error_for("# nothing\n").find("q.csv: no header row"), std::string::npos);
  EXPECT_NE(error_for(header + "1,0.1,1e999\n").find("is not a finite number"), std::string::npos);
}

// validate reports a broken table at the `path` value, before anything runs.
TEST(JointStates, ABrokenTableIsAParameterErrorOfPath) {
  plexus::testing::ScratchDir dir;
  const fs::path file = write(dir.path(), "q.csv", "stamp,left_s0\n0.0,oops\n");
  const std::string e = error_of([&] { StageHarness("joint_states", "{path: " + file.string() + "}"); });
  EXPECT_NE(e.find("parameter 'path'"), std::string::npos) << e;
  EXPECT_NE(e.find(file.string() + ":2: joint 'left_s0': 'oops' is not a number"),
            std::string::npos) << e;
}

TEST(JointStateFile, NearestRowPrefersTheEarlierOnATie) {
  plexus::SampleTable t = plexus::parse_sample_table("stamp,j\n1,0\n2,0\n4,0\n", "q.csv", "joint");
  EXPECT_EQ(t.nearest(-5), 0u);
  EXPECT_EQ(t.nearest(1.5), 0u);
  EXPECT_EQ(t.nearest(1.6), 1u);
  EXPECT_EQ(t.nearest(3.0), 1u);
  EXPECT_EQ(t.nearest(9.0), 2u);
}

}  // namespace
}  // namespace plexus::sources
