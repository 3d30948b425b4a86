// depth_images.hpp — the depth_images source: depth (and colour) image files, or a TUM RGB-D
// dataset folder, replayed one frame per tick with optional world-from-camera poses.
//
//   cv::Mat d = plexus::sources::read_depth_file("data/depth/0.pgm");  // CV_16UC1 or CV_32FC1
//   auto poses = plexus::sources::read_poses("pose.txt");     // TUM lines, or 7 columns
//   auto tum = plexus::sources::associate_tum("rgbd_dataset_freiburg1_xyz", 0.02);
//   // tum.frames[i].depth, .color, .pose; tum.skipped = depth frames without a match
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <plexus/playlist.hpp>
#include <plexus/stage.hpp>
#include <plexus/types/images.hpp>

namespace plexus::sources {

// The file decoded as cv::imread(IMREAD_UNCHANGED) would; a 16-bit single-channel image
// (CV_16UC1), or a 32-bit float one (metres). Unreadable files, 8-bit images, multi-channel
// images, a FIFO or device, a header claiming more than 8192 x 8192 pixels and whatever OpenCV
// refuses are plexus::Error naming the file.
cv::Mat read_depth_file(const std::filesystem::path& file);
// The same decoded as cv::imread(IMREAD_COLOR): BGR CV_8UC3; unreadable is plexus::Error.
cv::Mat read_color_file(const std::filesystem::path& file);

struct DepthFramePose {
  std::optional<double> stamp;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
};

// One pose per line, `stamp tx ty tz qx qy qz qw` (TUM, scalar last) or the same without the
// stamp; '#' lines and blank lines skipped. A quaternion norm off 1 by more than 1e-3, a
// translation beyond 1e6 m, a token that is not a finite number, or a column count other than
// 7 or 8 is plexus::Error naming file and line; a FIFO or device is refused unread.
std::vector<DepthFramePose> read_poses(const std::filesystem::path& file);

struct TumFrame {
  double stamp = 0.0;  // the depth image's stamp
  std::filesystem::path depth;
  std::optional<std::filesystem::path> color;  // when rgb.txt exists
  std::optional<Eigen::Isometry3d> pose;       // when groundtruth.txt exists
};
struct TumAssociation {
  std::vector<TumFrame> frames;
  std::size_t skipped = 0;  // depth frames without an rgb or groundtruth entry within max_dt
};

// The TUM RGB-D benchmark layout: depth.txt (`stamp file` lines, required), rgb.txt and
// groundtruth.txt (optional). Each depth frame, in depth.txt order, takes the nearest-stamp rgb
// and groundtruth entry; frames without one within max_dt seconds are skipped. A listed file
// that does not exist is plexus::Error.
TumAssociation associate_tum(const std::filesystem::path& folder, double max_dt);

class DepthImages final : public plexus::Stage {
 public:
  static plexus::StageContract contract();
  void configure(const plexus::Params& params) override;
  void process(plexus::StageContext& ctx) override;
  void finish(plexus::Results& results) override;

 private:
  struct Frame {
    double stamp = 0.0;
    std::filesystem::path depth;
    std::optional<std::filesystem::path> color;
    std::optional<Eigen::Isometry3d> pose;
  };
  std::vector<Frame> frames_;
  plexus::PinholeIntrinsics intrinsics_;
  double depth_scale_ = 1000.0;
  bool tum_ = false;
  plexus::Playlist playlist_;
  std::size_t skipped_ = 0;
};

}  // namespace plexus::sources
