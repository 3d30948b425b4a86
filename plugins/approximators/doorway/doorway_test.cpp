// plugins/approximators/doorway/doorway_test.cpp — the floor rectangle, the doorway edge,
// P_entry and the impingements on a synthetic vehicle the test builds: a floor of known pose
// with noise, a seat front and a dashboard beyond its ends, clutter outside, ground around,
// pedals and a steering wheel inside.
//
//   ninja -C build doorway_test && PLEXUS_PLUGIN_PATH=build/lib/plexus/plugins build/tests/doorway_test
#include <cmath>
#include <limits>
#include <random>

#include <plexus/testing/gtest.hpp>
#include <plexus/types/cloud.hpp>
#include <plexus/types/navigation.hpp>
#include <plexus/types/pose.hpp>

#include "doorway.hpp"

namespace plexus::approximators {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Truth {
  double cx = 1.6, cy = 0.3, yaw = 1.2, length = 0.5, width = 1.1, height = 0.25;
  Eigen::Vector2d u() const { return {std::cos(yaw), std::sin(yaw)}; }
  Eigen::Vector2d v() const { return {-std::sin(yaw), std::cos(yaw)}; }
  pcl::PointXYZ at(double a, double b, double z) const {
    const Eigen::Vector2d p = Eigen::Vector2d(cx, cy) + a * u() + b * v();
    return pcl::PointXYZ(float(p.x()), float(p.y()), float(z));
  }
};

// The vehicle's points; `impinging` counts the pedal and wheel points it put in.
plexus::Cloud vehicle(const Truth& t, std::size_t& impinging) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003), unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005);
  plexus::Cloud c;
  c.frame_id = "world";
  for (double a = -t.length / 2 + 0.005; a < t.length / 2; a += 0.01)
    for (double b = -t.width / 2 + 0.005; b < t.width / 2; b += 0.01)
      c.points.push_back(t.at(a + jitter(rng), b + jitter(rng), t.height + noise(rng)));
  // The seat's front beyond +length/2 and the dashboard beyond -length/2, floor to 0.7/0.9 m.
  for (double b = -t.width / 2; b < t.width / 2; b += 0.01)
    for (double z = t.height + 0.01; z < 0.9; z += 0.01) {
      if (z < 0.7) c.points.push_back(t.at(t.length / 2 + 0.03 + 0.03 * unit(rng), b, z));
      c.points.push_back(t.at(-t.length / 2 - 0.03 - 0.03 * unit(rng), b, z));
    }
  // Ground around the vehicle and clutter in the floor slice well outside it.
  for (int i = 0; i < 4000; ++i)
    c.points.push_back(pcl::PointXYZ(float(-1 + 4 * unit(rng)), float(-2 + 4 * unit(rng)),
                                     float(noise(rng))));
  for (int i = 0; i < 600; ++i) {
    const double a = (unit(rng) - 0.5) * 4, b = (unit(rng) - 0.5) * 4;
    if (std::abs(a) < t.length / 2 + 0.2 && std::abs(b) < t.width / 2 + 0.2) continue;
    c.points.push_back(t.at(a, b, 0.15 + 0.25 * unit(rng)));
  }
  impinging = 0;
  // Two pedals 6-11 cm above the floor, a steering wheel 0.7 m above it.
  for (double side : {-0.2, 0.2})
    for (double a = -0.18; a < -0.12; a += 0.01)
      for (double b = side - 0.02; b < side + 0.02; b += 0.01, ++impinging)
        c.points.push_back(t.at(a, b, t.height + 0.06 + 0.05 * unit(rng)));
  for (int k = 0; k < 90; ++k, ++impinging)
    c.points.push_back(t.at(-0.05 + 0.15 * std::cos(k * 4 * kDeg),
                            0.25 + 0.15 * std::sin(k * 4 * kDeg), t.height + 0.7));
  return c;
}

double yaw_difference(double a, double b) {  // modulo 180 deg: a rectangle's symmetry
  return std::abs(std::remainder(a - b, M_PI));
}

void expect_truth(const FloorRectangle& r, const Truth& t, double tol_xy, double tol_size,
                  double tol_yaw) {
  ASSERT_TRUE(r.found) << r.why;
  EXPECT_NEAR(r.cx, t.cx, tol_xy);
  EXPECT_NEAR(r.cy, t.cy, tol_xy);
  EXPECT_NEAR(r.length, t.length, tol_size);
  EXPECT_NEAR(r.width, t.width, tol_size);
  EXPECT_LE(yaw_difference(r.yaw, t.yaw), tol_yaw);
  EXPECT_NEAR(r.height, t.height, 0.005);
}

void expect_entry(const plexus::PlanarPose& e, const Truth& t, double standoff) {
  // The +v side faces the robot at the origin; P_entry before its midpoint, facing -v.
  const Eigen::Vector2d want = Eigen::Vector2d(t.cx, t.cy) + (t.width / 2 + standoff) * t.v();
  EXPECT_NEAR(e.x, want.x(), 0.03);
  EXPECT_NEAR(e.y, want.y(), 0.03);
  const Eigen::Vector2d in = -t.v();
  EXPECT_LE(std::abs(std::remainder(e.yaw - std::atan2(in.y(), in.x()), 2 * M_PI)), 3 * kDeg);
}

TEST(Doorway, AxisKnownFindsTheFloorTheEdgeAndTheImpingements) {
  const Truth t;
  std::size_t impinging = 0;
  const plexus::Cloud cloud = vehicle(t, impinging);
  const Eigen::Vector2d point = Eigen::Vector2d(t.cx, t.cy) - 0.4 * t.u();
  const std::string params = "{mode: axis_known, axis: [" + std::to_string(point.x()) + ", " +
                             std::to_string(point.y()) + ", " + std::to_string(t.yaw / kDeg) +
                             "], vehicle_width: 1.1, along_range: [-1, 1], standoff: 0.3}";
  plexus::testing::StageHarness door("doorway", params);
  door.set_input("cloud", cloud);
  door.run();
  const auto r = door.output<FloorRectangle>("floor");
  ASSERT_TRUE(r);
  expect_truth(*r, t, 0.02, 0.03, 0.001);
  EXPECT_EQ(r->edge, 1);
  const auto entry = door.output<plexus::Goal>("entry");
  ASSERT_TRUE(entry);
  expect_entry(entry->pose, t, 0.3);
  const auto edge = door.output<plexus::Path>("edge");
  ASSERT_EQ(edge->poses.size(), 2u);
  EXPECT_NEAR(edge->length, r->length, 1e-9);
  EXPECT_EQ(r->impingements, impinging);
  EXPECT_EQ(door.output<plexus::Cloud>("impingements")->size(), impinging);
}

TEST(Doorway, GeneralModeFindsTheFloorWithinBounds) {
  const Truth t;
  std::size_t impinging = 0;
  const plexus::Cloud cloud = vehicle(t, impinging);
  plexus::testing::StageHarness door(
      "doorway", "{mode: general, samples: 400, length_range: [0.3, 0.8], "
                 "width_range: [0.8, 1.5], center_box: [0, -2, 3, 2], standoff: 0.3}");
  door.set_input("cloud", cloud);
  door.run();
  const auto r = door.output<FloorRectangle>("floor");
  ASSERT_TRUE(r);
  expect_truth(*r, t, 0.03, 0.04, 3 * kDeg);
  expect_entry(door.output<plexus::Goal>("entry")->pose, t, 0.3);
  EXPECT_NEAR(double(r->impingements), double(impinging), 0.05 * impinging);
}

TEST(Doorway, IsDeterministicForASeed) {
  const Truth t;
  std::size_t impinging = 0;
  const plexus::Cloud cloud = vehicle(t, impinging);
  DoorwayOptions o;
  o.axis_known = false;
  o.center_box = {0, -2, 3, 2};
  const FloorRectangle a = find_doorway(cloud, o, Eigen::Vector2d::Zero());
  const FloorRectangle b = find_doorway(cloud, o, Eigen::Vector2d::Zero());
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.score, b.score);
}

TEST(Doorway, EmptyAndFloorlessCloudsAreAClearResult) {
  plexus::testing::StageHarness door("doorway", "{axis: [0, 0, 0]}");
  plexus::Cloud empty;
  empty.frame_id = "world";
  door.set_input("cloud", empty);
  door.run();
  EXPECT_FALSE(door.output<FloorRectangle>("floor")->found);
  EXPECT_EQ(door.output<FloorRectangle>("floor")->why, "empty cloud");
  EXPECT_FALSE(door.has_output("entry"));
  EXPECT_TRUE(door.output<plexus::Path>("edge")->poses.empty());
  // Ground and a wall, nothing horizontal in the floor slice.
  plexus::Cloud floorless;
  floorless.frame_id = "world";
  for (int i = 0; i < 50; ++i)
    for (int k = 0; k < 80; ++k) {
      floorless.points.push_back(pcl::PointXYZ(0.02f * i, 0.02f * k, 0.0f));
      floorless.points.push_back(pcl::PointXYZ(1.5f, 0.02f * i, 0.01f * k));
    }
  door.set_input("cloud", floorless);
  door.run();
  const auto r = door.output<FloorRectangle>("floor");
  EXPECT_FALSE(r->found);
  EXPECT_NE(r->why.find("no floor"), std::string::npos) << r->why;
  EXPECT_FALSE(door.has_output("entry"));
  EXPECT_EQ(door.output<plexus::Cloud>("impingements")->size(), 0u);
  EXPECT_EQ(door.results().series().at("found").values(), (std::vector<double>{0, 0}));
}

// The axis from input `vehicle`: its origin and the yaw of its x axis, replacing a wrong
// `axis` parameter on that frame; the same rectangle as with the right parameter.
TEST(Doorway, VehiclePoseGivesTheAxis) {
  const Truth t;
  std::size_t impinging = 0;
  const plexus::Cloud cloud = vehicle(t, impinging);
  plexus::Pose car;
  const Eigen::Vector2d origin = Eigen::Vector2d(t.cx, t.cy) - 0.4 * t.u();
  car.world_from_sensor.translation() = Eigen::Vector3d(origin.x(), origin.y(), 0.0);
  car.world_from_sensor.linear() = Eigen::AngleAxisd(t.yaw, Eigen::Vector3d::UnitZ()).matrix();
  for (const char* axis : {"", ", axis: [-3.0, 2.0, 40.0]"}) {
    plexus::testing::StageHarness door(
        "doorway", std::string("{vehicle_width: 1.1, along_range: [-1, 1], standoff: 0.3") +
                       axis + "}");
    door.set_input("cloud", cloud);
    door.set_input("vehicle", car);
    door.run();
    const auto r = door.output<FloorRectangle>("floor");
    expect_truth(*r, t, 0.02, 0.03, 1e-9);
    expect_entry(door.output<plexus::Goal>("entry")->pose, t, 0.3);
    EXPECT_EQ(r->impingements, impinging);
  }
}

// axis_known without the parameter and without a vehicle pose on the frame: a counted frame
// saying so, no P_entry. A vehicle pose in general mode, non-finite, in another frame or
// standing on its nose, and `axis` with mode general: errors naming what was expected.
TEST(Doorway, MissingOrWrongAxisIsClear) {
  const Truth t;
  std::size_t impinging = 0;
  const plexus::Cloud cloud = vehicle(t, impinging);
  plexus::testing::StageHarness door("doorway", "{}");
  door.set_input("cloud", cloud);
  door.run();
  EXPECT_FALSE(door.output<FloorRectangle>("floor")->found);
  EXPECT_NE(door.output<FloorRectangle>("floor")->why.find("no axis"), std::string::npos);
  EXPECT_FALSE(door.has_output("entry"));
  EXPECT_EQ(door.results().counters().at("no_axis"), 1);
  EXPECT_EQ(door.results().counters().count("no_floor"), 0u);

  EXPECT_THROW(plexus::testing::StageHarness("doorway", "{mode: general, axis: [0, 0, 0]}"),
               plexus::Error);
  plexus::Pose car;
  plexus::testing::StageHarness general("doorway", "{mode: general}");
  general.set_input("cloud", cloud);
  general.set_input("vehicle", car);
  EXPECT_THROW(general.run(), plexus::Error);
  plexus::Pose bad = car;
  bad.world_from_sensor.translation().x() = std::nan("");
  plexus::Pose elsewhere = car;
  elsewhere.frame_id = "map";
  plexus::Pose nose_down = car;
  nose_down.world_from_sensor.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).matrix();
  for (const plexus::Pose& p : {bad, elsewhere, nose_down}) {
    plexus::testing::StageHarness known("doorway", "{}");
    known.set_input("cloud", cloud);
    known.set_input("vehicle", p);
    EXPECT_THROW(known.run(), plexus::Error);
  }
}

// NaN points are skipped (the same rectangle with and without them); a non-finite robot pose
// is an error; a cloud whose points are all NaN or outside the floor slice is a counted frame.
TEST(Doorway, NonFinitePointsAndPosesAndAnEmptySlice) {
  const Truth t;
  std::size_t impinging = 0;
  const plexus::Cloud clean = vehicle(t, impinging);
  plexus::Cloud dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 500; ++i)
    dirty.points.push_back(pcl::PointXYZ(i % 3 ? 1.6f : nan, i % 3 == 1 ? nan : 0.3f, nan));
  DoorwayOptions o;
  const Eigen::Vector2d point = Eigen::Vector2d(t.cx, t.cy) - 0.4 * t.u();
  o.axis = {point.x(), point.y(), t.yaw};
  o.vehicle_width = 1.1;
  const FloorRectangle a = find_doorway(clean, o, Eigen::Vector2d::Zero());
  const FloorRectangle b = find_doorway(dirty, o, Eigen::Vector2d::Zero());
  ASSERT_TRUE(b.found) << b.why;
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.impingements, b.impingements);

  plexus::testing::StageHarness door("doorway", "{axis: [0, 0, 0]}");
  plexus::Pose robot;
  robot.world_from_sensor.translation().y() = std::numeric_limits<double>::infinity();
  door.set_input("cloud", clean);
  door.set_input("robot", robot);
  EXPECT_THROW(door.run(), plexus::Error);

  plexus::Cloud outside_slice;
  outside_slice.frame_id = "world";
  for (int i = 0; i < 400; ++i) {
    outside_slice.points.push_back(pcl::PointXYZ(0.01f * i, 0.0f, 0.02f));  // ground
    outside_slice.points.push_back(pcl::PointXYZ(0.01f * i, 0.0f, 1.9f));   // roof
    outside_slice.points.push_back(pcl::PointXYZ(nan, nan, nan));
  }
  plexus::testing::StageHarness counted("doorway", "{axis: [0, 0, 0]}");
  counted.set_input("cloud", outside_slice);
  counted.run();
  const auto r = counted.output<FloorRectangle>("floor");
  EXPECT_FALSE(r->found);
  EXPECT_EQ(r->why, "no floor: 0 points in the floor slice");
  EXPECT_EQ(r->slice_points, 0u);
  EXPECT_EQ(counted.results().counters().at("no_floor"), 1);
  EXPECT_FALSE(counted.has_output("entry"));
}

}  // namespace
}  // namespace plexus::approximators
