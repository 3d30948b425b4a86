// obstacle_jsonl_test.cpp — the JSON line format and the whole-line file writer, directly.
#include "obstacle_jsonl.hpp"


#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"

namespace plexus::sinks {
namespace {

using nlohmann::json;
using plexus::sinks::JsonlFile;
using plexus::sinks::obstacles_json_line;
using plexus::testing::ScratchDir;

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Values chosen to catch lossy formatting: 0.1, 1/3, tiny, huge, negative, an int64 id.
plexus::Obstacles two_obstacles() {
  plexus::Obstacles obs;
  obs.stamp = 1234.000123456789;
  plexus::Obstacle a;
  a.id = std::int64_t{1} << 40;
  a.state = plexus::ObstacleState::real;
  a.centroid = Eigen::Vector3d(0.1, 1.0 / 3.0, -2.5e10);
  a.line_ssvs.push_back({Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6.000000000000001), 0.02});
  a.point_ssvs.push_back({Eigen::Vector3d(1e-300, -0.0, 7), 0.05});
  a.point_ssvs.push_back({Eigen::Vector3d(0.99, 0.21, 0.1), 1.0 / 7.0});
  plexus::Obstacle b;
  b.id = 3;
  b.state = plexus::ObstacleState::phantom;
  b.centroid = Eigen::Vector3d(2.04, -0.02, 0.08);
  obs.objects = {a, b};
  return obs;
}

void expect_vector(const json& j, const Eigen::Vector3d& v) {
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j[k].get<double>(), v[k]) << j.dump();
}

TEST(ObstacleJsonl, TheLineParsesBackToExactlyTheValuesWritten) {
  const plexus::Obstacles obs = two_obstacles();
  const std::string line = obstacles_json_line(17, obs);
  ASSERT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "one frame, one line";
  const json j = json::parse(line);
  EXPECT_EQ(j.at("frame").get<std::int64_t>(), 17);
  EXPECT_EQ(j.at("stamp").get<double>(), obs.stamp);
  const json& objects = j.at("obstacles");
  ASSERT_EQ(objects.size(), 2u);

  const json& a = objects[0];
  EXPECT_EQ(a.at("id").get<std::int64_t>(), std::int64_t{1} << 40);
  EXPECT_EQ(a.at("state"), "real");
  expect_vector(a.at("centroid"), obs.objects[0].centroid);
  const json& parts = a.at("parts");
  ASSERT_EQ(parts.size(), 3u);  // two point-SSVs first, then the line-SSV
  EXPECT_EQ(parts[0].at("shape"), "point");
  expect_vector(parts[0].at("center"), obs.objects[0].point_ssvs[0].center);
  EXPECT_EQ(parts[0].at("radius").get<double>(), 0.05);
  EXPECT_EQ(parts[1].at("shape"), "point");
  EXPECT_EQ(parts[1].at("radius").get<double>(), 1.0 / 7.0);
  EXPECT_EQ(parts[2].at("shape"), "line");
  expect_vector(parts[2].at("p1"), obs.objects[0].line_ssvs[0].p1);
  expect_vector(parts[2].at("p2"), obs.objects[0].line_ssvs[0].p2);
  EXPECT_EQ(parts[2].at("radius").get<double>(), 0.02);
  EXPECT_EQ(parts[0].size(), 3u);
  EXPECT_EQ(parts[2].size(), 4u);

  const json& b = objects[1];
  EXPECT_EQ(b.at("id").get<std::int64_t>(), 3);
  EXPECT_EQ(b.at("state"), "phantom");
  EXPECT_TRUE(b.at("parts").is_array());
  EXPECT_TRUE(b.at("parts").empty());
}

TEST(ObstacleJsonl, NumbersUseTheShortestRoundTripForm) {
  plexus::Obstacles obs;
  obs.stamp = 0.1;
  plexus::Obstacle o;
  o.id = 1;
  o.centroid = Eigen::Vector3d(1.0, 0.3, 1e21);
  obs.objects.push_back(o);
  const std::string line = obstacles_json_line(0, obs);
  EXPECT_NE(line.find("\"stamp\": 0.1,"), std::string::npos) << line;
  EXPECT_NE(line.find("\"centroid\": [1,0.3,1e+21]"), std::string::npos) << line;
}

TEST(ObstacleJsonl, AnEmptyListIsAnEmptyArray) {
  plexus::Obstacles obs;
  obs.stamp = 1.0;
  const std::string line = obstacles_json_line(5, obs);
  EXPECT_EQ(line, "{\"frame\": 5, \"stamp\": 1, \"obstacles\": []}\n");
  EXPECT_TRUE(json::parse(line).at("obstacles").empty());
}

std::string error_of(const plexus::Obstacles& obs) {
  try {
    obstacles_json_line(9, obs);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ObstacleJsonl, NaNOrInfinityAnywhereIsAnErrorNamingWhere) {
  plexus::Obstacles obs = two_obstacles();
  obs.objects[0].line_ssvs[0].p2.y() = std::numeric_limits<double>::quiet_NaN();
  std::string msg = error_of(obs);
  EXPECT_NE(msg.find("frame 9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("obstacle 1099511627776"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line-SSV 0 p2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;

  obs = two_obstacles();
  obs.objects[1].centroid.z() = std::numeric_limits<double>::infinity();
  msg = error_of(obs);
  EXPECT_NE(msg.find("obstacle 3: the centroid is infinite"), std::string::npos) << msg;

  obs = two_obstacles();
  obs.objects[0].point_ssvs[1].radius = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(obs).find("point-SSV 1 radius"), std::string::npos);
  // (A NaN stamp cannot reach the sink: plexus::Stamp refuses NaN where it is made.)
}

TEST(JsonlFile, CreatesFoldersTruncatesAndAppendsWholeLines) {
  ScratchDir dir;
  const auto path = dir / "a" / "b" / "obstacles.jsonl";
  {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << "stale content of an earlier run\n";
  }
  JsonlFile file(path);
  EXPECT_EQ(read_all(path), "") << "opening truncates";
  file.append("{\"frame\": 0}\n");
  file.append("{\"frame\": 1}\n");
  EXPECT_EQ(file.bytes_written(), 26u);
  file.close();
  file.close();  // idempotent
  EXPECT_EQ(read_all(path), "{\"frame\": 0}\n{\"frame\": 1}\n");
  EXPECT_THROW(file.append("{}\n"), plexus::Error);
}

TEST(JsonlFile, AnUnopenablePathIsAnErrorNamingIt) {
  ScratchDir dir;
  const auto blocker = dir / "not_a_folder";
  std::ofstream(blocker) << "x";
  try {
    JsonlFile file(blocker / "obstacles.jsonl");
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("not_a_folder"), std::string::npos) << e.what();
  }
}

TEST(JsonlFile, AFailedWriteIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  JsonlFile file("/dev/full");
  try {
    file.append("{\"frame\": 0}\n");
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write to '/dev/full'"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(file.bytes_written(), 0u);
}

}  // namespace
}  // namespace plexus::sinks
