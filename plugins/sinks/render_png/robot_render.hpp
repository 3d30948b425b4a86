// robot_render.hpp — one frame of seed 001's self-identification as a picture: the camera's
// view with every point coloured by its category, the skeleton, the sphere model and, per arm,
// the collision points and the avoidance velocity (the seed's Figs. 10, 11 and 14).
//
//   plexus::sinks::RobotScene scene{*cloud};
//   scene.categories = &categories->values; scene.roi_of_point = &index_map->target;
//   scene.skeleton = skeleton.get(); scene.spheres = spheres.get(); scene.collisions = c.get();
//   cv::Mat picture = plexus::sinks::render_robot(scene, {525, 525, 319.5, 239.5});
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "plexus/types/cloud.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sinks {

struct RobotScene {
  const plexus::Cloud& cloud;  // organized, camera frame
  const std::vector<std::uint32_t>* categories = nullptr;  // robot_category per ROI point
  const std::vector<std::int32_t>* roi_of_point = nullptr;  // original point -> ROI point
  const plexus::Skeleton* skeleton = nullptr;
  const plexus::SphereModel* spheres = nullptr;
  const plexus::CollisionPoints* collisions = nullptr;
};

struct PinholeIntrinsics {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
};

// BGR, the cloud's width x height. Throws plexus::Error when the cloud is not organized or the
// categories do not fit the index map.
cv::Mat render_robot(const RobotScene& scene, const PinholeIntrinsics& k);

// The colour (BGR) of a robot_category in the picture.
cv::Scalar category_colour(std::uint32_t category);

}  // namespace plexus::sinks
