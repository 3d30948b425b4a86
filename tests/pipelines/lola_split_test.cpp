// tests/pipelines/lola_split_test.cpp — Lola's recording pipeline split across two processes
// over DDS (issue 13, "Split across processes"): `plexus run pipelines/lola_split_b.yaml`
// (subscribes, pairs cloud and pose by stamp, segmenter -> ssv -> tracker -> JSONL) and then
// `plexus run pipelines/lola_split_a.yaml` (recorded frames -> world -> feet crop -> voxels ->
// PointCloud2 + PoseStamped) run as two child processes on the loopback Cyclone configuration and
// a domain of their own; B's obstacles.jsonl must be byte-identical to the one-process run of
// lola_recording.yaml over the same frames. The children inherit PLEXUS_PLUGIN_PATH from ctest.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dds_loopback.hpp"
#include "plexus/testing/gtest.hpp"
#include "process.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kSource = PLEXUS_TEST_SOURCE_DIR;
const fs::path kRecording = kSource / ".." / "shared" / "data" / "lola_recording";
// lola_recording.yaml's own frame count: the 4 recorded frames looped.
constexpr int kFrames = 30;
constexpr std::chrono::seconds kChildLimit{120};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Where two obstacle files differ, line by line: the stamps of both (what a lossy stamp round
// trip changes first) and whether the lines differ only in them.
std::string describe_difference(const std::string& split, const std::string& one_process) {
  const auto a = lines_of(split), b = lines_of(one_process);
  std::ostringstream out;
  out << "lines: split " << a.size() << ", one process " << b.size() << "\n";
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] == b[i]) continue;
    auto ja = nlohmann::json::parse(a[i]), jb = nlohmann::json::parse(b[i]);
    out << "frame " << i << ": stamp split " << ja["stamp"].dump() << ", one process "
        << jb["stamp"].dump();
    ja.erase("stamp");
    jb.erase("stamp");
    out << (ja == jb ? " (the rest equal)" : " (the obstacles differ too)") << "\n";
  }
  return out.str();
}

struct Obstacles {
  std::string split, one_process;  // obstacles.jsonl of lola_split_b and of lola_recording
};

// B, then A, as two children on the loopback configuration, a domain and topics of their own;
// then lola_recording.yaml in one process.
void run_split_and_one_process(Obstacles& result) {
  const plexus::testing::ScratchDir scratch;
  const std::string domain = std::to_string(plexus::ros2::unique_test_domain());
  const std::string voxels_topic = plexus::ros2::unique_test_topic("voxels");
  const std::string pose_topic = plexus::ros2::unique_test_topic("pose");
  const fs::path out_a = scratch.path() / "a", out_b = scratch.path() / "b";
  const fs::path reference = scratch.path() / "one_process";

  auto command = [&](const char* pipeline, const fs::path& out, std::vector<std::string> more) {
    std::vector<std::string> argv{PLEXUS_EXE, "run", (kSource / "pipelines" / pipeline).string(),
                                  "--out", out.string(), "--quiet", "--set",
                                  "frames=" + std::to_string(kFrames)};
    for (const auto& s : more) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    return argv;
  };
  std::vector<std::string> a_sets{
      "cloud_out.topic=" + voxels_topic, "pose_out.topic=" + pose_topic,
      "cloud_out.domain=" + domain, "pose_out.domain=" + domain,
      "cloud_out.cyclonedds_config=loopback", "pose_out.cyclonedds_config=loopback"};
  // B first: its readers exist before A's writers wait for them (A would wait up to 30 s).
  plexus::test::ChildProcess b(plexus::test::start_process(command(
      "lola_split_b.yaml", out_b,
      {"source.topic=" + voxels_topic, "source.pose_topic=" + pose_topic,
       "source.domain=" + domain, "source.cyclonedds_config=loopback"})));
  plexus::test::ChildProcess a(
      plexus::test::start_process(command("lola_split_a.yaml", out_a, a_sets)));

  bool killed_a = false, killed_b = false;
  const auto result_a = a.wait_for(kChildLimit, killed_a);
  const auto result_b = b.wait_for(kChildLimit, killed_b);
  ASSERT_FALSE(killed_a) << "lola_split_a did not end within " << kChildLimit.count() << " s";
  ASSERT_FALSE(killed_b) << "lola_split_b did not end within " << kChildLimit.count() << " s";
  ASSERT_EQ(result_a.exit_code, 0) << result_a.err;
  ASSERT_EQ(result_b.exit_code, 0) << result_b.err;

  const auto ref = plexus::test::run_process(
      command("lola_recording.yaml", reference, {"pictures.enabled=false"}));
  ASSERT_EQ(ref.exit_code, 0) << ref.err;

  result.split = plexus::test::file_contents(out_b / "obstacles.jsonl");
  result.one_process = plexus::test::file_contents(reference / "obstacles.jsonl");
  ASSERT_EQ(static_cast<int>(lines_of(result.one_process).size()), kFrames);
}

// lola_recording.yaml as it is: stamps i / 30 s, which a double of seconds could not carry
// through builtin_interfaces/Time (20 of the 30 lines differed in "stamp" before plexus kept
// nanoseconds). The requirement: byte-identical.
TEST(LolaSplit, TwoProcessesOverDdsGiveTheOneProcessObstacles) {
  if (!fs::exists(kRecording / "params.txt"))
    GTEST_SKIP() << "the Lola recording is absent: " << kRecording;
  Obstacles o;
  ASSERT_NO_FATAL_FAILURE(run_split_and_one_process(o));
  EXPECT_TRUE(o.split == o.one_process)
      << "the split run's obstacles differ from the one-process run's\n"
      << describe_difference(o.split, o.one_process);
}

}  // namespace
