// twist_jsonl_test.cpp — the line format of twist_jsonl, and the sink through StageHarness: one
// parseable line per tick, "twist": null on a tick without a command, NaN refused.
#include "twist_jsonl.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include <nlohmann/json.hpp>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"

namespace plexus::sinks {
namespace {

using nlohmann::json;
using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

plexus::Twist command(double v, double w, double stamp) {
  plexus::Twist t;
  t.linear.x() = v;
  t.angular.z() = w;
  t.stamp = stamp;
  return t;
}

std::vector<json> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(all.empty() || all.back() == '\n') << "the last line is not whole";
  std::vector<json> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = all.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(json::parse(all.substr(start, end - start)));
  return lines;
}

TEST(TwistJsonl, ACommandLine) {
  const std::string line = twist_json_line(3, command(0.2, -0.1, 0.1));
  ASSERT_EQ(line.back(), '\n');
  const json j = json::parse(line);
  EXPECT_EQ(j.at("frame"), 3);
  EXPECT_EQ(j.at("stamp").get<double>(), 0.1);
  EXPECT_EQ(j.at("linear"), json::parse("[0.2, 0, 0]"));
  EXPECT_EQ(j.at("angular"), json::parse("[0, 0, -0.1]"));
  EXPECT_FALSE(j.contains("twist"));
}

TEST(TwistJsonl, ATickWithoutACommand) {
  const json with_clock = json::parse(no_twist_json_line(4, 0.4));
  EXPECT_EQ(with_clock, json::parse(R"({"frame": 4, "stamp": 0.4, "twist": null})"));
  const json without = json::parse(no_twist_json_line(5, std::nullopt));
  EXPECT_EQ(without, json::parse(R"({"frame": 5, "twist": null})"));
}

TEST(TwistJsonl, RefusesNaNNamingTheFrameAndField) {
  try {
    twist_json_line(2, command(NAN, 0, 0));
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2, linear is NaN"), std::string::npos) << e.what();
  }
}

TEST(TwistJsonlStage, OneLinePerTickUnderTheOutputFolder) {
  ScratchDir dir;
  {
    StageHarness sink("twist_jsonl", "{path: g1/cmd.jsonl}", dir.path());
    sink.set_tick_stamp(0.0);
    sink.run();  // no command yet
    for (int i = 1; i <= 3; ++i) {
      sink.set_tick_stamp(0.1 * i);
      sink.set_input("twist", command(0.1 * i, 0.05, 0.1 * i));
      sink.run();
    }
    sink.finish();
    EXPECT_EQ(sink.results().counters().at("lines"), 4);
    EXPECT_EQ(sink.results().counters().at("commands"), 3);
    EXPECT_EQ(sink.results().counters().at("no_command"), 1);
  }
  const std::vector<json> lines = read_lines(dir / "g1" / "cmd.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_TRUE(lines[0].at("twist").is_null());
  EXPECT_EQ(lines[0].at("stamp").get<double>(), 0.0);
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(lines[i].at("frame"), i);
    EXPECT_DOUBLE_EQ(lines[i].at("linear")[0].get<double>(), 0.1 * i);
    EXPECT_EQ(lines[i].at("angular")[2].get<double>(), 0.05);
    for (const auto& [key, value] : lines[i].items()) EXPECT_FALSE(value.is_null()) << key;
  }
}

TEST(TwistJsonlStage, ABadValueWritesNothingForTheTick) {
  ScratchDir dir;
  StageHarness sink("twist_jsonl", "{}", dir.path());
  sink.set_input("twist", command(0.1, 0, 0));
  sink.run();
  sink.set_input("twist", command(0.1, INFINITY, 0.1));
  EXPECT_THROW(sink.run(), plexus::Error);
  sink.finish();
  EXPECT_EQ(read_lines(dir / "cmd_vel.jsonl").size(), 1u);
}

}  // namespace
}  // namespace plexus::sinks
