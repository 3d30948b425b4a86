// pose_file.hpp — reads world-from-camera poses: a trajectory file in TUM order (one pose per
// line), or the params.txt of a lepp3 recording (one row per frame, matched by frame number).
//
//   auto poses = plexus::sources::read_pose_file("poses.txt");   // std::vector<StampedPose>
//   Eigen::Vector3d in_world = poses[0].world_from_camera * in_camera;
//   if (poses[0].stamp) use(*poses[0].stamp);
//
// Each line is `stamp tx ty tz qx qy qz qw` (the TUM RGB-D benchmark's columns: the quaternion
// with its scalar LAST) or the same without the stamp (`tx ty tz qx qy qz qw`, as slambook's
// pose.txt); all lines of a file have the same form. Blank lines and lines starting with '#'
// are skipped. A quaternion whose norm is within kQuaternionNormTolerance of 1 is normalised
// (files print 6 digits); any other is an error, as is a NaN or infinite value, a token that is
// not a number, a translation beyond kMaxTranslation metres, a line longer than
// kMaxPoseLineBytes or a line of another column count — each plexus::Error "FILE:LINE: ...".
// The file is read with plexus::read_input_file: a FIFO, a device (/dev/zero) or a file larger
// than kMaxPoseFileBytes is refused before anything is read.
//
//   auto rows = plexus::sources::read_lepp3_params("lola_recording/params.txt");
//   // rows[i].frame_num, rows[i].pose.world_from_camera (rotation orthonormalised), no stamp
//
// A lepp3 row (the recordings of am-lola/lepp3, seed 000's implementation) has 19
// columns: camera translation t (3), rotation R (9, row by row), stance-foot odometry t_odo
// (3), phi_z_odo, stance, frame_num, stamp. R maps world axes into camera axes, so the
// world-from-camera rotation is Rᵀ; the file prints 3 decimals, so Rᵀ is replaced by the
// nearest rotation (SVD), and an R further than kLepp3RotationTolerance from every rotation (in
// any entry) is an error, as is a t or t_stance_odo beyond kMaxTranslation. As lepp3's OdoCoordinateTransformer does, the odometry moves the
// camera into the odometry frame: world = Rz(phi_z_odo)ᵀ (Rᵀ p + t + t_odo) (the identity for
// recordings with zero odometry, as lola_recording). Stance and stamp are read but not used:
// the recordings' stamps are all 1, so time comes from the frame rate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace plexus::sources {

inline constexpr double kQuaternionNormTolerance = 1e-3;
// Largest entry-wise distance between a lepp3 Rᵀ and its nearest rotation (the recording's
// entries are off by up to 0.036).
inline constexpr double kLepp3RotationTolerance = 0.1;
inline constexpr std::size_t kLepp3Columns = 19;
// Bounds past which a pose file is broken, not a trajectory: 1000 km from the origin, a line
// of 4 KiB (a lepp3 row is about 120 bytes), 256 MiB (a TUM ground truth of a long sequence
// is a few MB).
inline constexpr double kMaxTranslation = 1e6;
inline constexpr std::size_t kMaxPoseLineBytes = 4096;
inline constexpr std::size_t kMaxPoseFileBytes = std::size_t{256} << 20;

struct StampedPose {
  std::optional<double> stamp;  // seconds; set when the file has the stamp column
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  int line = 0;                 // 1-based line in the file, for messages
};

// Throws plexus::Error for a missing or unreadable file too. An empty file gives no poses.
std::vector<StampedPose> read_pose_file(const std::filesystem::path& file);
// The same from the file's text; `file` names it in messages.
std::vector<StampedPose> parse_pose_file(const std::string& text, const std::string& file);

struct Lepp3Row {
  std::int64_t frame_num = 0;
  StampedPose pose;  // world from camera; stamp unset (see above)
};

// The rows of a lepp3 params.txt in file order; blank lines and '#' lines (the header) are
// skipped. Throws plexus::Error naming file and line for a missing file, a row of another
// column count, a token that is not a finite number, a frame_num that is not a non-negative
// integer or repeats an earlier row's, and a rotation that is a reflection or too far from
// any rotation.
std::vector<Lepp3Row> read_lepp3_params(const std::filesystem::path& file);
std::vector<Lepp3Row> parse_lepp3_params(const std::string& text, const std::string& file);

}  // namespace plexus::sources
