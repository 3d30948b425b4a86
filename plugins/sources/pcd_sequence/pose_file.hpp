// pose_file.hpp — reads a trajectory file in TUM order: one world-from-camera pose per line.
//
//   auto poses = pcd_sequence::read_pose_file("poses.txt");   // std::vector<StampedPose>
//   Eigen::Vector3d in_world = poses[0].world_from_camera * in_camera;
//   if (poses[0].stamp) use(*poses[0].stamp);
//
// Each line is `stamp tx ty tz qx qy qz qw` (the TUM RGB-D benchmark's columns: the quaternion
// with its scalar LAST) or the same without the stamp (`tx ty tz qx qy qz qw`, as slambook's
// pose.txt); all lines of a file have the same form. Blank lines and lines starting with '#'
// are skipped. A quaternion whose norm is within kQuaternionNormTolerance of 1 is normalised
// (files print 6 digits); any other is an error, as is a NaN or infinite value, a token that is
// not a number, or a line of another column count — each plexus::Error naming file and line.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace pcd_sequence {

inline constexpr double kQuaternionNormTolerance = 1e-3;

struct StampedPose {
  std::optional<double> stamp;  // seconds; set when the file has the stamp column
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  int line = 0;                 // 1-based line in the file, for messages
};

// Throws plexus::Error for a missing or unreadable file too. An empty file gives no poses.
std::vector<StampedPose> read_pose_file(const std::filesystem::path& file);

}  // namespace pcd_sequence
