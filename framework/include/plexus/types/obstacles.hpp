// plexus/types/obstacles.hpp — objects approximated by swept-sphere volumes (port "Obstacles").
//
// Seed 000 (IV, Fig. 3): an object is a union of point-SSVs (spheres) and line-SSVs
// (capsules). `centroid` is the centroid of the object's points (what the obstacle pool
// matches on, IV-F), not of its SSVs.
//
//   plexus::Obstacle o;
//   o.id = 7; o.state = plexus::ObstacleState::real;
//   o.point_ssvs.push_back({Eigen::Vector3d(1, 0, 0.1), 0.05});
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct PointSsv {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct LineSsv {
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

enum class ObstacleState { phantom, real };
const char* to_string(ObstacleState state);

struct Obstacle {
  std::int64_t id = 0;
  ObstacleState state = ObstacleState::phantom;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, world frame
  std::vector<PointSsv> point_ssvs;
  std::vector<LineSsv> line_ssvs;
};

struct Obstacles {
  std::vector<Obstacle> objects;
  std::string frame_id = "world";
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Obstacles, "Obstacles")
