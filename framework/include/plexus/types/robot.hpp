// plexus/types/robot.hpp — a robot seeing itself: joint states, its skeleton in the sensor
// frame, the sphere model learnt from its points, and the collision points of its arms
// (port types "JointState", "Skeleton", "SphereModel", "CollisionPoints"; seed 001).
//
//   plexus::JointState q;                       // from joint_states
//   q.names = {"left_s0", "left_s1"}; q.positions = {0.1, -0.4};
//   double s1 = q.position("left_s1").value();
//
//   const plexus::SkeletonChain* left = skeleton.chain("left");   // from forward_kinematics
//   for (std::size_t k = 0; k < left->points.size(); ++k)
//     use(left->points[k], left->point_link[k], left->movable(left->point_link[k]));
//
// Every position is in the frame named by `frame_id` (the camera's optical frame in the
// Baxter pipeline: eq. 3 maps robot-frame points into it). Units are metres and radians.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

// Named joint positions (rad; metres for a prismatic joint), one sample.
struct JointState {
  std::vector<std::string> names;
  std::vector<double> positions;  // positions[i] is joint names[i]
  Stamp stamp;

  // The position of `name`; nullopt when the state has no such joint.
  std::optional<double> position(std::string_view name) const;
};

// One kinematic chain of the skeleton (seed 001, eqs. 2, 3 and 5): the joint positions X_0..X_n
// in the sensor frame as a polyline — with the corner points the DH `d` and `a` offsets make
// inserted, so a link is one straight segment — and the interpolation points x_k on it.
struct SkeletonChain {
  std::string name;                      // "left", "right", "torso", ...
  std::vector<Eigen::Vector3f> joints;   // polyline vertices; joints.front() is the base X_0
  std::vector<std::uint8_t> link_movable;  // per link (joints[i] -> joints[i+1]): 1 when a
                                           // joint of the chain moves it (eq. 12's links)
  Eigen::Vector3f end_effector = Eigen::Vector3f::Zero();  // X_n (eq. 11)
  std::vector<Eigen::Vector3f> points;       // x_k (eq. 5): m per link from its start (j = 0..m-1),
                                             // then the chain's last vertex once (j = m)
  std::vector<std::uint32_t> point_link;     // the link each x_k lies on (a link's start)

  std::size_t links() const { return link_movable.size(); }
  bool movable(std::uint32_t link) const { return link < link_movable.size() && link_movable[link]; }
};

struct Skeleton {
  std::vector<SkeletonChain> chains;
  std::string frame_id;
  Stamp stamp;

  // The chain called `name`; nullptr when there is none.
  const SkeletonChain* chain(std::string_view name) const;
  // x_k of every chain, in chain order (the set eq. 6 minimises over).
  std::size_t point_count() const;
};

// The simplified robot model (seed 001, 3.3.1 and eq. 10): a sphere at each interpolation
// point x_k of each chain, its radius learnt from the robot's points. Radii start at 0.
struct SphereChain {
  std::string name;                         // the skeleton chain's name
  std::vector<Eigen::Vector3f> centres;     // x_k
  std::vector<float> radii;                 // r*_k, filtered (eq. 10)
  std::vector<std::uint32_t> link;          // the link each sphere belongs to
  std::vector<std::uint8_t> movable;        // 1 when that link is movable
  std::vector<std::uint32_t> support;       // points of X_k in this frame (T_k gate, Alg. 3)
};

struct SphereModel {
  std::vector<SphereChain> chains;
  std::string frame_id;
  Stamp stamp;

  const SphereChain* chain(std::string_view name) const;
};

// The nearest obstacle of one arm (seed 001, 3.5 and 4.2). distance is the clearance
// ‖x_k − p_co‖ − r*_k (negative: the point is inside sphere k); p_cr the point of sphere k's
// surface facing p_co; velocity ẋ_o of eq. 16 (m/s), zero beyond d_o.
struct CollisionPoint {
  float distance = 0.0f;
  std::uint32_t sphere = 0;                               // k, index into the chain's spheres
  Eigen::Vector3f p_cr = Eigen::Vector3f::Zero();
  Eigen::Vector3f p_co = Eigen::Vector3f::Zero();          // raw, this frame
  Eigen::Vector3f p_co_filtered = Eigen::Vector3f::Zero(); // p*_co (eq. 13)
  Eigen::Vector3f velocity = Eigen::Vector3f::Zero();      // ẋ_o (eq. 16)
};

struct ArmCollision {
  std::string chain;                       // "left", "right"
  std::optional<CollisionPoint> nearest;   // nullopt: no obstacle point within d_obs
};

struct CollisionPoints {
  std::vector<ArmCollision> arms;
  std::string frame_id;
  Stamp stamp;

  const ArmCollision* arm(std::string_view chain) const;
};

// The per-point categories of self-identification (seed 001, 3.3–3.4), carried as Labels
// aligned with the cloud: each producer documents them on its port.
namespace robot_category {
inline constexpr std::uint32_t outside = 0;         // outside the ROI, or no return
inline constexpr std::uint32_t robot = 1;           // P_r
inline constexpr std::uint32_t obstacle_left = 2;   // P_ol
inline constexpr std::uint32_t obstacle_right = 3;  // P_or
inline constexpr std::uint32_t obstacle_both = 4;   // in P_ol and P_or
inline constexpr std::uint32_t operated = 5;        // P_d, the operated object
inline constexpr std::uint32_t other = 6;           // the rest of P_ROI
inline constexpr std::uint32_t count = 7;
// "outside", "robot", ...; "unknown" beyond count.
const char* name(std::uint32_t category);
}  // namespace robot_category

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::JointState, "JointState")
PLEXUS_PORT_TYPE(plexus::Skeleton, "Skeleton")
PLEXUS_PORT_TYPE(plexus::SphereModel, "SphereModel")
PLEXUS_PORT_TYPE(plexus::CollisionPoints, "CollisionPoints")
