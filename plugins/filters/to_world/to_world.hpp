// to_world.hpp — moves a camera-frame cloud into the world frame with the frame's pose
// (seed 000, IV-A: clouds are analysed in a world frame W fixed to the ground at the start).
//
//   plexus::Cloud world = plexus::filters::transform_to_world(*camera_cloud, *pose);
//   // world.frame_id == plexus::kWorldFrame; same width × height, NaN where the input had one
//
// The checks come first and throw plexus::Error: a cloud already in the world frame, a cloud
// whose frame is not the pose's sensor frame (when the pose names one), a pose whose parent
// frame is not the world, a pose with NaN/inf or a non-orthonormal rotation.
#pragma once

#include "plexus/types/cloud.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::filters {

// Throws plexus::Error (prefixed "to_world: ") when `pose` cannot take `cloud` into the world.
void require_transformable(const Cloud& cloud, const Pose& pose);

// world_from_sensor applied to every point, in float like the points themselves; organisation,
// stamp and non-finite points are kept (a NaN coordinate makes the whole output point NaN).
// The PCL sensor origin/orientation are composed with the pose, so they keep naming the
// sensor's position in the (now world) frame of the cloud.
Cloud transform_to_world(const Cloud& cloud, const Pose& pose);

}  // namespace plexus::filters
