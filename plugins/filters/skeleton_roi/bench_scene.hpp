// bench_scene.hpp — a synthetic VGA-sized scene for the Baxter benches (header-only, no test
// data needed): a Baxter-sized skeleton (torso + two 7-link arms, m = 4 points per link,
// 71 x_k) 2.6 m in front of the camera, and a VGA organized cloud of it — a floor and a back
// wall, a table, the arms' surface and clutter near them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/types/robot.hpp"

namespace plexus::bench {

inline plexus::SkeletonChain bench_chain(const char* name, const std::vector<Eigen::Vector3f>& joints,
                                         bool movable, int m) {
  plexus::SkeletonChain c;
  c.name = name;
  c.joints = joints;
  c.link_movable.assign(joints.size() - 1, movable ? 1 : 0);
  c.end_effector = joints.back();
  for (std::size_t i = 0; i + 1 < joints.size(); ++i)
    for (int j = 0; j < m; ++j) {  // seed 001, eq. 5
      c.points.push_back(joints[i] + (static_cast<float>(j) / m) * (joints[i + 1] - joints[i]));
      c.point_link.push_back(static_cast<std::uint32_t>(i));
    }
  c.points.push_back(joints.back());
  c.point_link.push_back(static_cast<std::uint32_t>(joints.size() - 2));
  return c;
}

// Camera frame: x right, y down, z forward. The robot faces the camera at z ≈ 2.6 m.
inline plexus::Skeleton bench_skeleton() {
  using V = Eigen::Vector3f;
  plexus::Skeleton s;
  const float depth = 1.0f;  // added to every z below
  s.frame_id = "camera";
  s.chains.push_back(bench_chain("torso", {V(0, 0.9f, 1.8f), V(0, 0.3f, 1.8f), V(0, -0.1f, 1.8f),
                                           V(0, -0.3f, 1.8f)}, false, 4));
  for (float side : {-1.0f, 1.0f})
    s.chains.push_back(bench_chain(
        side < 0 ? "left" : "right",
        {V(side * 0.06f, 0.0f, 1.75f), V(side * 0.25f, -0.05f, 1.7f), V(side * 0.33f, 0.0f, 1.65f),
         V(side * 0.45f, 0.15f, 1.55f), V(side * 0.5f, 0.2f, 1.5f), V(side * 0.48f, 0.35f, 1.35f),
         V(side * 0.45f, 0.38f, 1.3f), V(side * 0.4f, 0.45f, 1.22f)},
        true, 4));
  for (auto& chain : s.chains) {
    for (auto& q : chain.joints) q.z() += depth;
    for (auto& q : chain.points) q.z() += depth;
    chain.end_effector.z() += depth;
  }
  return s;
}

// An organized 640 × 480 cloud (f = 525 px, principal point at the centre) as a depth camera
// sees the scene: per pixel the nearest of `samples` surface points — a back wall (z = 4 m) and
// a floor (y = 0.9 m), a table in front of the robot, the robot's surface (6 cm around its
// skeleton) and clutter blobs 0.3–0.6 m off the arms; NaN where no sample landed. About 90 %
// of the 307 200 pixels have a point, and the ROI (r_ROI = 0.4 m) holds ~15 % of them, as in
// the seed's Fig. 4 (13.7 %).
inline pcl::PointCloud<pcl::PointXYZ> bench_cloud(const plexus::Skeleton& skeleton,
                                                  std::size_t samples = 1500000, unsigned seed = 1) {
  constexpr int kWidth = 640, kHeight = 480;
  constexpr float kF = 525.0f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> axis;  // points along the arms and torso
  for (const auto& c : skeleton.chains)
    for (std::size_t i = 0; i + 1 < c.joints.size(); ++i)
      for (int j = 0; j < 20; ++j)
        axis.push_back(c.joints[i] + (j / 20.0f) * (c.joints[i + 1] - c.joints[i]));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZ> cloud(kWidth, kHeight, pcl::PointXYZ(nan, nan, nan));
  cloud.is_dense = false;
  for (std::size_t i = 0; i < samples; ++i) {
    const float pick = u(rng);
    Eigen::Vector3f p;
    if (pick < 0.45f) {
      p = Eigen::Vector3f(-4.0f + 8.0f * u(rng), -3.7f + 4.6f * u(rng), 4.0f);
    } else if (pick < 0.65f) {
      p = Eigen::Vector3f(-4.0f + 8.0f * u(rng), 0.9f, 0.8f + 3.2f * u(rng));
    } else if (pick < 0.75f) {
      p = Eigen::Vector3f(-0.8f + 1.6f * u(rng), 0.6f, 1.5f + 0.5f * u(rng));
    } else if (pick < 0.93f) {
      p = axis[static_cast<std::size_t>(u(rng) * (axis.size() - 1))] +
          0.06f * Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    } else {
      const Eigen::Vector3f dir = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
      p = axis[(i * 7919) % axis.size()] + (0.3f + 0.3f * u(rng)) * dir +
          0.04f * Eigen::Vector3f(g(rng), g(rng), g(rng));
    }
    if (p.z() < 0.3f) continue;
    const long col = std::lround(kF * p.x() / p.z() + (kWidth - 1) / 2.0f);
    const long row = std::lround(kF * p.y() / p.z() + (kHeight - 1) / 2.0f);
    if (col < 0 || col >= kWidth || row < 0 || row >= kHeight) continue;
    pcl::PointXYZ& pixel = cloud.at(static_cast<int>(col), static_cast<int>(row));
    if (!(pixel.z <= p.z())) pixel = pcl::PointXYZ(p.x(), p.y(), p.z());
  }
  return cloud;
}

}  // namespace plexus::bench
