// collision_jsonl_test.cpp — the line format of collision_jsonl, and the sink through
// StageHarness: one parseable line per frame under the output folder, null arms, NaN refused.
#include "collision_jsonl.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"

namespace plexus::sinks {
namespace {

using nlohmann::json;
using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

plexus::CollisionPoints collisions(float distance) {
  plexus::CollisionPoints c;
  c.stamp = 0.25;
  plexus::CollisionPoint cp;
  cp.distance = distance;
  cp.sphere = 14;
  cp.p_cr = {0.1f, 0.2f, 0.3f};
  cp.p_co = {0.1f, 0.3f, 0.3f};
  cp.p_co_filtered = {0.1f, 0.35f, 0.3f};
  cp.velocity = {0, -0.3f, 0};
  c.arms = {{"left", cp}, {"right", std::nullopt}};
  return c;
}

TEST(CollisionJsonl, OneLineWithBothArms) {
  const std::string line = collisions_json_line(3, collisions(0.1f));
  ASSERT_EQ(line.back(), '\n');
  const json j = json::parse(line);
  EXPECT_EQ(j.at("frame"), 3);
  EXPECT_EQ(j.at("stamp").get<double>(), 0.25);
  const json& left = j.at("arms").at("left");
  EXPECT_EQ(left.at("distance").get<double>(), 0.1);  // floats in their own shortest form
  EXPECT_EQ(left.at("sphere"), 14);
  EXPECT_EQ(left.at("p_co_filtered")[1].get<double>(), 0.35);
  EXPECT_EQ(left.at("velocity")[1].get<double>(), -0.3);
  EXPECT_TRUE(j.at("arms").at("right").is_null());
}

TEST(CollisionJsonl, RefusesNaNNamingTheArmAndField) {
  try {
    collisions_json_line(2, collisions(NAN));
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2, arm 'left': distance is NaN"), std::string::npos)
        << e.what();
  }
}

TEST(CollisionJsonlStage, WritesOneLinePerFrameUnderTheOutputFolder) {
  ScratchDir dir;
  {
    StageHarness sink("collision_jsonl", "{path: baxter/c.jsonl}", dir.path());
    sink.set_input("collisions", collisions(0.1f));
    sink.run();
    sink.set_input("collisions", plexus::CollisionPoints{});
    sink.run();
    sink.finish();
    EXPECT_EQ(sink.results().counters().at("lines"), 2);
  }
  std::ifstream in(dir / "baxter" / "c.jsonl");
  std::vector<json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(json::parse(line));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].at("frame"), 0);
  EXPECT_EQ(lines[1].at("frame"), 1);
  EXPECT_TRUE(lines[1].at("arms").empty());
}

TEST(CollisionJsonlStage, ABadValueWritesNothingForTheFrame) {
  ScratchDir dir;
  StageHarness sink("collision_jsonl", "{}", dir.path());
  sink.set_input("collisions", collisions(NAN));
  EXPECT_THROW(sink.run(), plexus::Error);
  sink.finish();
  std::ifstream in(dir / "collisions.jsonl");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(all, "");
}

}  // namespace
}  // namespace plexus::sinks
