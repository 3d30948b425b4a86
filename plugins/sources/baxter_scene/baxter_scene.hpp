// baxter_scene.hpp — seed 001's embedded scene: an eye-to-hand Kinect watching a dual-arm
// Baxter, ray-cast per frame, with the ground truth a self-identification pipeline is scored
// against. No stage code here: baxter_scene_stage.cpp wraps it; tests and the bench use it.
//
//   using namespace plexus::sources;
//   BaxterScene scene(BaxterSceneConfig{});               // calibrates the hand's pass
//   const plexus::JointState q = scene.joints_at(t);      // Baxter's joint names, rad
//   std::vector<ScenePrimitive> shapes;
//   scene.primitives_at(t, q, shapes);                    // robot (base) frame
//   BaxterRenderer renderer(PinholeCamera{});
//   renderer.render(shapes, scene, DepthModel{}, frame, cloud, labels);   // camera frame
//   const plexus::CollisionPoints truth = scene.truth(shapes);            // camera frame
//
// The robot frame is Baxter's `base` (x forward, y left, z up); the arms follow the same DH
// chains (plexus::dh_polyline) as the forward_kinematics stage: baxter_arm_chain().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "depth_camera.hpp"
#include "plexus/kinematics.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sources {

// What a primitive belongs to. Ground-truth labels are by object: robot_category::robot for
// the arms, torso, head and pedestal; operated for the held box; other for everything else.
enum class BaxterPart : std::uint8_t {
  left_arm, right_arm, torso, held_box, hand, table, clutter
};

// One convex shape of the scene, in the robot frame.
struct ScenePrimitive {
  enum class Kind : std::uint8_t { capsule, box };
  Kind kind = Kind::capsule;
  BaxterPart part = BaxterPart::clutter;
  bool movable = false;  // an arm's shape on a movable link (seed 001, eq. 12's links)
  // capsule: the points within `radius` of the segment a–b (a sphere when a == b)
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  // box: robot_from_box places the box's centre and axes; half extents along them
  Eigen::Isometry3d robot_from_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();

  std::uint32_t category() const;  // robot_category of the part
  bool obstacle() const;           // neither robot nor operated object: hand, table, clutter
};

// The nearest points of two shapes: distance between their surfaces (negative when they
// overlap), the point on the first and on the second.
struct NearestPair {
  double distance = 0.0;
  Eigen::Vector3d on_first = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_second = Eigen::Vector3d::Zero();
};
// Exact for capsule–capsule (closest points of two segments); capsule–box minimises the
// convex distance from the capsule's segment to the box by golden-section search (to 1e-12
// of the segment). The first shape must be a capsule.
NearestPair nearest_between(const ScenePrimitive& capsule, const ScenePrimitive& other);
// To the floor, the half-space below z = floor_z.
NearestPair nearest_to_floor(const ScenePrimitive& capsule, double floor_z);

// Baxter's arm as a standard-DH chain (data README, baxter_description row; Ju, Yang, Ma et
// al. 2014): the mount on the base, S0 in the mount, the seven rows, joints <side>_s0 ...
// <side>_w2. `left` false gives the right arm ("right", −y, −0.7854).
DhChain baxter_arm_chain(bool left);

// [x, y, z, roll, pitch, yaw] (m, rad; R = Rz(yaw)·Ry(pitch)·Rx(roll), as URDF) to a transform.
Eigen::Isometry3d pose_from_xyz_rpy(const std::vector<double>& xyz_rpy);
// The default camera_from_robot: the camera 2.2 m in front of the base and 1.2 m above it,
// looking back and 38.4° down at the arms and the table (the point (0.45, 0, −0.19) of the
// base frame is on its optical axis).
std::vector<double> default_camera_from_robot();

struct BaxterSceneConfig {
  Eigen::Isometry3d camera_from_robot = pose_from_xyz_rpy(default_camera_from_robot());
  double period = 10.0;          // s: joints and hand repeat with this period
  double rate_hz = 30.0;         // frame f is at t = f / rate_hz
  double hand_clearance = 0.08;  // m: the hand's closest pass to the left arm's surface
  double clothing = 0.0;         // m added to the left forearm's radius (seed 001, Fig. 13)
  double d_obs = 0.3;            // m: truth reports no obstacle beyond this (eq. 12)
  double floor_z = -0.93;        // m: the floor in the base frame
};

class BaxterScene {
 public:
  // Throws plexus::Error when the hand cannot be made to pass at hand_clearance.
  explicit BaxterScene(const BaxterSceneConfig& config);

  const BaxterSceneConfig& config() const { return config_; }
  const DhChain& chain(bool left) const { return left ? left_ : right_; }

  // The true joint angles at time t: sinusoids of a few tenths of a radian around a working
  // pose with both arms in front of the torso. 14 joints, left_s0 .. left_w2, right_s0 ...
  JointState joints_at(double t) const;
  // Every shape at time t with the arms at `joints` (robot frame), into `out` (reused).
  void primitives_at(double t, const JointState& joints, std::vector<ScenePrimitive>& out) const;
  // Per arm ("left", "right"): the true nearest pair between the arm's movable shapes and the
  // obstacles (hand, table, clutter, floor), in the camera frame; nullopt beyond d_obs.
  CollisionPoints truth(const std::vector<ScenePrimitive>& shapes, double stamp) const;
  // The true nearest pair of one arm in the robot frame (no d_obs cut).
  NearestPair nearest_obstacle(const std::vector<ScenePrimitive>& shapes, bool left) const;

  // Frames in one period (the hand's pass is calibrated over these).
  std::int64_t frames_per_period() const;
  // How far outward (+y) of the left forearm's midpoint the hand's path runs (calibrated).
  double hand_lift() const { return hand_lift_; }

 private:
  void add_arm(bool left, const JointState& joints, std::vector<ScenePrimitive>& out) const;
  void add_hand(double t, double lift, std::vector<ScenePrimitive>& out) const;
  double hand_distance(double lift) const;  // min over a period of hand to left arm

  BaxterSceneConfig config_;
  DhChain left_, right_;
  Eigen::Vector3d pass_point_ = Eigen::Vector3d::Zero();
  double hand_lift_ = 0.0;
};

// Ray-casts the shapes (and the floor) into an organized cloud with Kinect-like noise.
class BaxterRenderer {
 public:
  explicit BaxterRenderer(const PinholeCamera& camera);

  // `labels` per pixel: the category (robot_category) of the shape hit; 0 where no return.
  // The result depends only on the arguments (frame seeds the noise with depth.seed).
  void render(const std::vector<ScenePrimitive>& shapes, const BaxterSceneConfig& config,
              const DepthModel& depth, std::uint64_t frame,
              pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels);

  const PinholeCamera& camera() const { return rays_.camera(); }

 private:
  PixelRays rays_;
  std::vector<double> depth_;  // per pixel, the nearest hit so far (scratch)
};

}  // namespace plexus::sources
