// baxter_scene_test.cpp — tests of the Baxter scene (kinematics, shapes, ground truth, ray
// casting) and of the `baxter_scene` source stage as a pipeline loads it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baxter_scene.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sources {
namespace {

DepthModel exact_depth() {
  DepthModel depth;
  depth.noise_k = 0.0;
  depth.resolution = 0.0;
  return depth;
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Signed distance from a robot-frame point to a shape's surface, written independently of the
// ray caster and of nearest_between.
double signed_distance(const ScenePrimitive& s, const Eigen::Vector3d& p) {
  if (s.kind == ScenePrimitive::Kind::capsule) return distance_to_segment(p, s.a, s.b) - s.radius;
  const Eigen::Vector3d d = (s.robot_from_box.inverse() * p).cwiseAbs() - s.half;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

std::vector<double> chain_angles(const DhChain& chain, const JointState& q) {
  std::vector<double> angles;
  for (const auto& name : chain.joints) angles.push_back(q.position(name).value());
  return angles;
}

struct Frame {
  std::vector<ScenePrimitive> shapes;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  JointState joints;
};

Frame render_frame(const BaxterScene& scene, double t, const DepthModel& depth) {
  Frame f;
  f.joints = scene.joints_at(t);
  scene.primitives_at(t, f.joints, f.shapes);
  BaxterRenderer renderer(PinholeCamera{});
  renderer.render(f.shapes, scene.config(), depth, 0, f.cloud, f.labels);
  return f;
}

TEST(BaxterKinematics, TheArmsStartAtTheS0AxesOfTheUrdf) {
  // Data README: the S0 axes sit at (0.064027, ±0.259027, 0.129626) in the base frame.
  for (const bool left : {true, false}) {
    const DhChain chain = baxter_arm_chain(left);
    ASSERT_EQ(chain.rows.size(), 7u);
    EXPECT_EQ(chain.joints.front(), left ? "left_s0" : "right_s0");
    EXPECT_EQ(chain.joints.back(), left ? "left_w2" : "right_w2");
    const Eigen::Vector3d s0 = chain.base_from_chain.translation();
    EXPECT_NEAR(s0.x(), 0.064027, 1e-6);
    EXPECT_NEAR(s0.y(), left ? 0.259027 : -0.259027, 1e-6);
    EXPECT_NEAR(s0.z(), 0.129626, 1e-6);
  }
}

TEST(BaxterScene, TheArmShapesFollowDhPolylineOfTheJointState) {
  const BaxterScene scene(BaxterSceneConfig{});
  for (const double t : {0.0, 1.7, 4.2}) {
    const JointState q = scene.joints_at(t);
    ASSERT_EQ(q.names.size(), 14u);
    EXPECT_EQ(q.stamp, t);
    std::vector<ScenePrimitive> shapes;
    scene.primitives_at(t, q, shapes);
    for (const bool left : {true, false}) {
      const ChainPolyline line = dh_polyline(baxter_arm_chain(left), chain_angles(scene.chain(left), q));
      ASSERT_EQ(line.vertices.size(), 8u);
      const BaxterPart part = left ? BaxterPart::left_arm : BaxterPart::right_arm;
      std::vector<const ScenePrimitive*> links;
      for (const auto& s : shapes)
        if (s.part == part && (s.a - s.b).norm() > 1e-6) links.push_back(&s);
      // The 7 links in order, then the gripper bar.
      ASSERT_GE(links.size(), 7u);
      for (std::size_t k = 0; k < 7; ++k) {
        EXPECT_LT((links[k]->a - line.vertices[k]).norm(), 1e-12) << "link " << k;
        EXPECT_LT((links[k]->b - line.vertices[k + 1]).norm(), 1e-12) << "link " << k;
        EXPECT_EQ(links[k]->movable, line.link_movable[k] != 0);
      }
    }
  }
}

TEST(BaxterScene, JointsMoveSmoothlyAroundTheWorkingPose) {
  const BaxterScene scene(BaxterSceneConfig{});
  const JointState q0 = scene.joints_at(0.0);
  double largest_step = 0.0, largest_swing = 0.0;
  for (int f = 1; f < 300; ++f) {
    const JointState q = scene.joints_at(f / 30.0);
    const JointState previous = scene.joints_at((f - 1) / 30.0);
    for (std::size_t j = 0; j < q.positions.size(); ++j) {
      largest_step = std::max(largest_step, std::abs(q.positions[j] - previous.positions[j]));
      largest_swing = std::max(largest_swing, std::abs(q.positions[j] - q0.positions[j]));
    }
  }
  EXPECT_LT(largest_step, 0.03) << "rad per frame at 30 Hz";
  EXPECT_GT(largest_swing, 0.2) << "both arms move by a few tenths of a radian";
  const JointState after_period = scene.joints_at(10.0);
  for (std::size_t j = 0; j < q0.positions.size(); ++j)
    EXPECT_NEAR(after_period.positions[j], q0.positions[j], 1e-9) << "periodic";
}

TEST(BaxterScene, ElbowsAndWristsStandOutAtLeastThreeCentimetres) {
  const BaxterScene scene(BaxterSceneConfig{});
  std::vector<ScenePrimitive> shapes;
  scene.primitives_at(0.0, scene.joints_at(0.0), shapes);
  std::vector<double> link_radii, joint_radii;
  for (const auto& s : shapes) {
    if (s.part != BaxterPart::left_arm) continue;
    ((s.a - s.b).norm() > 1e-6 ? link_radii : joint_radii).push_back(s.radius);
  }
  ASSERT_EQ(joint_radii.size(), 2u);  // elbow, wrist
  EXPECT_GE(joint_radii[0] - 0.06, 0.03) << "elbow beyond the upper arm";
  EXPECT_GE(joint_radii[1] - 0.05, 0.03) << "wrist beyond the forearm";
  EXPECT_GT(*std::max_element(link_radii.begin(), link_radii.end()) -
                *std::min_element(link_radii.begin(), link_radii.end()), 0.03)
      << "radii vary along the arm";
}

TEST(BaxterScene, ClothingThickensTheLeftForearmOnly) {
  BaxterSceneConfig clothed;
  clothed.clothing = 0.03;
  const BaxterScene plain(BaxterSceneConfig{}), dressed(clothed);
  std::vector<ScenePrimitive> a, b;
  plain.primitives_at(0.0, plain.joints_at(0.0), a);
  dressed.primitives_at(0.0, dressed.joints_at(0.0), b);
  ASSERT_EQ(a.size(), b.size());
  int changed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].part == BaxterPart::hand) continue;  // its pass is recalibrated
    if (a[i].radius != b[i].radius) {
      ++changed;
      EXPECT_EQ(a[i].part, BaxterPart::left_arm);
      EXPECT_NEAR(b[i].radius - a[i].radius, 0.03, 1e-12);
    }
  }
  EXPECT_EQ(changed, 1);
}

TEST(BaxterScene, TheHeldBoxIsWithinThirtyCentimetresOfTheRightEndEffector) {
  const BaxterScene scene(BaxterSceneConfig{});
  for (int f = 0; f < 300; f += 10) {
    const JointState q = scene.joints_at(f / 30.0);
    std::vector<ScenePrimitive> shapes;
    scene.primitives_at(f / 30.0, q, shapes);
    const Eigen::Vector3d end =
        dh_polyline(scene.chain(false), chain_angles(scene.chain(false), q)).base_from_end.translation();
    int held = 0;
    for (const auto& s : shapes) {
      if (s.part != BaxterPart::held_box) continue;
      ++held;
      EXPECT_EQ(s.category(), robot_category::operated);
      EXPECT_LT((s.robot_from_box.translation() - end).norm(), 0.3);
    }
    EXPECT_EQ(held, 1);
  }
}

TEST(BaxterScene, ClutterStandsThirtyToSixtyCentimetresFromTheArms) {
  const BaxterScene scene(BaxterSceneConfig{});
  std::vector<double> nearest;
  for (int f = 0; f < scene.frames_per_period(); ++f) {
    std::vector<ScenePrimitive> shapes;
    scene.primitives_at(f / 30.0, scene.joints_at(f / 30.0), shapes);
    std::size_t k = 0;
    for (const auto& o : shapes) {
      if (o.part != BaxterPart::clutter) continue;
      double d = std::numeric_limits<double>::infinity();
      for (const auto& s : shapes)
        if ((s.part == BaxterPart::left_arm || s.part == BaxterPart::right_arm) && s.movable)
          d = std::min(d, nearest_between(s, o).distance);
      if (nearest.size() <= k) nearest.push_back(d);
      nearest[k] = std::min(nearest[k], d);
      ++k;
    }
  }
  ASSERT_GE(nearest.size(), 3u);
  for (const double d : nearest) {
    EXPECT_GE(d, 0.3);
    EXPECT_LE(d, 0.6);
  }
}

TEST(NearestBetween, MatchesDenseSamplingForCapsulesAndBoxes) {
  ScenePrimitive arm;
  arm.a = {0.1, 0.2, 0.3};
  arm.b = {0.6, -0.1, 0.1};
  arm.radius = 0.05;
  ScenePrimitive other_capsule;
  other_capsule.a = {0.3, 0.4, -0.2};
  other_capsule.b = {0.5, 0.1, 0.5};
  other_capsule.radius = 0.04;
  ScenePrimitive tilted_box;
  tilted_box.kind = ScenePrimitive::Kind::box;
  tilted_box.robot_from_box = Eigen::Translation3d(0.4, 0.3, -0.15) *
                              Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized());
  tilted_box.half = {0.1, 0.05, 0.08};
  for (const ScenePrimitive* other : {&other_capsule, &tilted_box}) {
    const NearestPair pair = nearest_between(arm, *other);
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 4000; ++i) {
      const Eigen::Vector3d p = arm.a + (arm.b - arm.a) * (i / 4000.0);
      sampled = std::min(sampled, signed_distance(*other, p) - arm.radius);
    }
    EXPECT_NEAR(pair.distance, sampled, 1e-6);
    EXPECT_NEAR(signed_distance(arm, pair.on_first), 0.0, 1e-9) << "p_cr on the arm's surface";
    EXPECT_NEAR(signed_distance(*other, pair.on_second), 0.0, 1e-9) << "p_co on the obstacle";
    EXPECT_NEAR((pair.on_first - pair.on_second).norm(), pair.distance, 1e-9);
  }
}

TEST(BaxterRenderer, TheArmIsWhereItsCapsuleIs) {
  // The pixel a capsule's centre projects to sees the capsule's near surface there.
  const BaxterScene scene(BaxterSceneConfig{});
  const Frame f = render_frame(scene, 0.0, exact_depth());
  const PinholeCamera camera;
  const Eigen::Isometry3d& T = scene.config().camera_from_robot;
  int checked = 0;
  // The forearms (link 4 of each arm's 7, in order), which nothing hides from this camera
  // (the upper arms pass behind the elbows, the wrist links behind the wrist spheres).
  for (const std::size_t first : {std::size_t{0}, std::size_t{10}}) {
   for (const std::size_t link : {std::size_t{4}}) {
    const ScenePrimitive& s = f.shapes[first + link];
    ASSERT_TRUE(s.part == BaxterPart::left_arm || s.part == BaxterPart::right_arm);
    const Eigen::Vector3d centre = T * (0.5 * (s.a + s.b));
    const int u = static_cast<int>(std::lround(camera.cx + camera.fx * centre.x() / centre.z()));
    const int v = static_cast<int>(std::lround(camera.cy + camera.fy * centre.y() / centre.z()));
    ASSERT_TRUE(u >= 0 && u < camera.width && v >= 0 && v < camera.height) << "in view";
    const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
    ASSERT_TRUE(std::isfinite(f.cloud.points[i].z));
    EXPECT_EQ(f.labels[i], robot_category::robot);
    // In front of the axis by at most the radius (the torso never hides the arms here).
    const double z = f.cloud.points[i].z;
    EXPECT_LT(z, centre.z());
    EXPECT_GT(z, centre.z() - s.radius - 0.005);
    const Eigen::Vector3d p = T.inverse() * f.cloud.points[i].getVector3fMap().cast<double>();
    EXPECT_NEAR(distance_to_segment(p, s.a, s.b), s.radius, 1e-4);
    ++checked;
   }
  }
  EXPECT_EQ(checked, 2);
}

TEST(BaxterRenderer, EveryLabelledPointLiesOnAShapeOfItsCategory) {
  const BaxterScene scene(BaxterSceneConfig{});
  const Frame f = render_frame(scene, 2.5, exact_depth());
  const Eigen::Isometry3d robot_from_camera = scene.config().camera_from_robot.inverse();
  std::vector<std::size_t> count(robot_category::count, 0);
  double worst = 0.0, worst_arm_axis = 0.0;
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    if (!std::isfinite(f.cloud.points[i].z)) {
      EXPECT_EQ(f.labels[i], robot_category::outside);
      continue;
    }
    ++count[f.labels[i]];
    const Eigen::Vector3d p = robot_from_camera * f.cloud.points[i].getVector3fMap().cast<double>();
    double on_shape = std::abs(p.z() - scene.config().floor_z);  // the floor is "other"
    if (f.labels[i] != robot_category::other) on_shape = std::numeric_limits<double>::infinity();
    double to_arm_axis = std::numeric_limits<double>::infinity();
    bool on_arm = false;
    for (const auto& s : f.shapes) {
      if (s.category() != f.labels[i]) continue;
      const double d = std::abs(signed_distance(s, p));
      on_shape = std::min(on_shape, d);
      if ((s.part == BaxterPart::left_arm || s.part == BaxterPart::right_arm) && d < 1e-4) {
        on_arm = true;
        to_arm_axis = std::min(to_arm_axis, distance_to_segment(p, s.a, s.b));
      }
    }
    worst = std::max(worst, on_shape);
    if (on_arm) worst_arm_axis = std::max(worst_arm_axis, to_arm_axis);
  }
  EXPECT_LT(worst, 1e-4) << "float coordinates of exact depths";
  EXPECT_LE(worst_arm_axis, 0.095 + 1e-4) << "arm points within the largest radius";
  EXPECT_GT(count[robot_category::robot], 10000u);
  EXPECT_GT(count[robot_category::operated], 100u);
  EXPECT_GT(count[robot_category::other], 10000u);
  EXPECT_EQ(count[robot_category::obstacle_left] + count[robot_category::obstacle_right] +
                count[robot_category::obstacle_both],
            0u)
      << "labels are by object";
}

TEST(BaxterRenderer, DropoutsRemoveAboutTheirShareOfTheReturns) {
  const BaxterScene scene(BaxterSceneConfig{});
  DepthModel depth = exact_depth();
  const Frame all = render_frame(scene, 0.0, depth);
  depth.dropout = 0.05;
  const Frame some = render_frame(scene, 0.0, depth);
  const auto returns = [](const Frame& f) {
    return std::count_if(f.cloud.points.begin(), f.cloud.points.end(),
                         [](const pcl::PointXYZ& p) { return std::isfinite(p.z); });
  };
  const double kept = static_cast<double>(returns(some)) / static_cast<double>(returns(all));
  EXPECT_NEAR(kept, 0.95, 0.005);
}

TEST(BaxterSceneSource, OutputsAnOrganizedVgaFrameJointsLabelsAndTruthAt30Hz) {
  plexus::testing::StageHarness source("baxter_scene");
  source.run();
  const auto cloud = source.output<Cloud>("cloud");
  const auto labels = source.output<Labels>("truth_labels");
  const auto joints = source.output<JointState>("joints");
  const auto truth = source.output<CollisionPoints>("truth");
  EXPECT_EQ(cloud->points.width, 640u);
  EXPECT_EQ(cloud->points.height, 480u);
  EXPECT_EQ(cloud->frame_id, "camera");
  EXPECT_EQ(labels->values.size(), cloud->size());
  EXPECT_EQ(joints->names.size(), 14u);
  EXPECT_EQ(joints->names[0], "left_s0");
  EXPECT_EQ(joints->names[13], "right_w2");
  EXPECT_EQ(truth->frame_id, "camera");
  ASSERT_EQ(truth->arms.size(), 2u);
  EXPECT_NE(truth->arm("left"), nullptr);
  EXPECT_NE(truth->arm("right"), nullptr);
  source.run();
  EXPECT_EQ(source.output<Cloud>("cloud")->stamp, 1.0 / 30.0);
  EXPECT_EQ(source.output<JointState>("joints")->stamp, 1.0 / 30.0);
  EXPECT_EQ(source.output<CollisionPoints>("truth")->stamp, 1.0 / 30.0);
}

// The minimum over the frames of one period of the left arm's true clearance.
double closest_left_pass(const std::string& params) {
  plexus::testing::StageHarness source("baxter_scene", params);
  double closest = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 300; ++f) {
    source.run();
    const auto& left = source.output<CollisionPoints>("truth")->arm("left")->nearest;
    if (left) closest = std::min(closest, static_cast<double>(left->distance));
  }
  return closest;
}

TEST(BaxterSceneSource, TheHandPassesTheLeftArmAtHandClearance) {
  const std::string small = "{width: 64, height: 48, fx: 52.5, fy: 52.5, ";
  EXPECT_NEAR(closest_left_pass(small + "hand_clearance: 0.08}"), 0.08, 0.005);
  EXPECT_NEAR(closest_left_pass(small + "hand_clearance: 0.15}"), 0.15, 0.005);
}

TEST(BaxterSceneSource, TruthPointsLieOnTheArmAndTheObstacleAtTheirDistance) {
  plexus::testing::StageHarness source("baxter_scene", "{width: 64, height: 48}");
  const BaxterScene scene(BaxterSceneConfig{});
  for (int f = 0; f < 120; ++f) {
    source.run();
    const double t = f / 30.0;
    std::vector<ScenePrimitive> shapes;
    scene.primitives_at(t, scene.joints_at(t), shapes);
    const auto truth = source.output<CollisionPoints>("truth");
    for (const auto& arm : truth->arms) {
      if (!arm.nearest) continue;
      const CollisionPoint& c = *arm.nearest;
      EXPECT_LE(c.distance, 0.3f);
      const Eigen::Isometry3d robot_from_camera = scene.config().camera_from_robot.inverse();
      const Eigen::Vector3d p_cr = robot_from_camera * c.p_cr.cast<double>();
      const BaxterPart part = arm.chain == "left" ? BaxterPart::left_arm : BaxterPart::right_arm;
      double on_arm = std::numeric_limits<double>::infinity();
      for (const auto& s : shapes)
        if (s.part == part && s.movable) on_arm = std::min(on_arm, std::abs(signed_distance(s, p_cr)));
      EXPECT_LT(on_arm, 1e-5);
      EXPECT_NEAR((c.p_cr - c.p_co).norm(), c.distance, 1e-5);
    }
  }
}

TEST(BaxterSceneSource, NoObstacleBeyondDObs) {
  plexus::testing::StageHarness source("baxter_scene", "{width: 64, height: 48, d_obs: 0.01}");
  source.run();
  for (const auto& arm : source.output<CollisionPoints>("truth")->arms)
    EXPECT_FALSE(arm.nearest.has_value()) << arm.chain;
}

TEST(BaxterSceneSource, TheSameSeedGivesTheSameFrames) {
  auto frame_bytes = [](const std::string& params, int ticks) {
    plexus::testing::StageHarness source("baxter_scene", params);
    for (int k = 0; k < ticks; ++k) source.run();
    const auto cloud = source.output<Cloud>("cloud");
    const auto* bytes = reinterpret_cast<const char*>(cloud->points.points.data());
    std::vector<char> out(bytes, bytes + cloud->size() * sizeof(pcl::PointXYZ));
    const auto& labels = source.output<Labels>("truth_labels")->values;
    const auto* label_bytes = reinterpret_cast<const char*>(labels.data());
    out.insert(out.end(), label_bytes, label_bytes + labels.size() * sizeof(std::uint32_t));
    return out;
  };
  EXPECT_EQ(frame_bytes("{seed: 3}", 2), frame_bytes("{seed: 3}", 2));
  EXPECT_NE(frame_bytes("{seed: 3}", 2), frame_bytes("{seed: 4}", 2));
}

TEST(BaxterSceneSource, FramesEndsTheStream) {
  plexus::testing::StageHarness source("baxter_scene", "{frames: 2, width: 64, height: 48}");
  source.run();
  source.run();
  EXPECT_FALSE(source.ended());
  source.run();
  EXPECT_TRUE(source.ended());
  EXPECT_FALSE(source.has_output("cloud"));
}

TEST(BaxterSceneSource, BadParametersAreErrors) {
  auto first_tick = [](const std::string& params) {
    plexus::testing::StageHarness source("baxter_scene", params);
    source.run();
  };
  EXPECT_THROW(first_tick("{hand_clearance: -0.1}"), plexus::Error);
  EXPECT_THROW(first_tick("{camera_from_robot: [0, 0, 2, 0, 0]}"), plexus::Error);
  EXPECT_THROW(first_tick("{period: 0.0}"), plexus::Error);
  EXPECT_THROW(first_tick("{clothing: 0.5}"), plexus::Error);
  EXPECT_THROW(first_tick("{dropout: 0.9}"), plexus::Error);
  EXPECT_THROW(first_tick("{rate_hz: 0.0}"), plexus::Error);
  EXPECT_THROW(first_tick("{width: 64, cx: 100.0}"), plexus::Error);
  EXPECT_NO_THROW(first_tick("{width: 64, height: 48, cx: 40.0}"));
}

}  // namespace
}  // namespace plexus::sources
