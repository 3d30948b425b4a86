// no_movement.hpp — the "no movement" decision of seed 002, V (docking waits until visual
// odometry reports no movement), its port type "NoMovement", and the detector behind it.
//
//   plexus::trackers::NoMovementDetector still(10, 0.01, 0.01);   // 10 frames, 1 cm, 0.01 rad
//   plexus::trackers::NoMovement m = still.update(pose);
//   if (m.still) take_the_final_measurement();
#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include <Eigen/Geometry>

#include "plexus/port_type.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::trackers {

struct NoMovement {
  bool still = false;        // the last `window` poses all lie within the thresholds
  int still_frames = 0;      // consecutive frames (this one included) that were still
  int window = 0;            // frames the decision looks at (the parameter N)
  int seen = 0;              // poses in the window so far (< window: not still yet)
  double translation = 0.0;  // m, largest distance of a pose in the window from the newest
  double rotation = 0.0;     // rad, largest rotation angle between a pose in the window and the newest
  std::string frame_id;      // the poses' parent frame
  double stamp = 0.0;        // the newest pose's stamp
};

class NoMovementDetector {
 public:
  NoMovementDetector(int frames, double translation, double rotation)
      : frames_(frames), translation_(translation), rotation_(rotation) {}

  NoMovement update(const Pose& pose) {
    if (!window_.empty() && pose.frame_id != frame_id_) window_.clear();
    frame_id_ = pose.frame_id;
    window_.push_back(pose.world_from_sensor);
    while (int(window_.size()) > frames_) window_.pop_front();
    NoMovement m;
    m.window = frames_;
    m.seen = int(window_.size());
    m.frame_id = pose.frame_id;
    m.stamp = pose.stamp;
    const Eigen::Isometry3d& newest = window_.back();
    for (const Eigen::Isometry3d& p : window_) {
      m.translation = std::max(m.translation, (p.translation() - newest.translation()).norm());
      const Eigen::AngleAxisd d(Eigen::Matrix3d(p.linear().transpose() * newest.linear()));
      m.rotation = std::max(m.rotation, std::abs(d.angle()));
    }
    m.still = m.seen == frames_ && m.translation < translation_ && m.rotation < rotation_;
    still_frames_ = m.still ? still_frames_ + 1 : 0;
    m.still_frames = still_frames_;
    return m;
  }

 private:
  int frames_;
  double translation_, rotation_;
  std::deque<Eigen::Isometry3d> window_;
  std::string frame_id_;
  int still_frames_ = 0;
};

}  // namespace plexus::trackers

PLEXUS_PORT_TYPE(plexus::trackers::NoMovement, "NoMovement")
