// plexus/rgbd.hpp — checks and conversions shared by the stages that take a colour image and
// its registered depth (visual odometry, OpenCV's RgbdOdometry).
//
//   plexus::require_registered(*color, *depth, "visual_odometry 'vo'");  // throws plexus::Error
//   cv::Mat z = plexus::depth_in_metres(*depth);   // CV_32FC1, 0 where there is no return
#pragma once

#include <string>

#include <opencv2/core/mat.hpp>

#include "plexus/types/images.hpp"

namespace plexus {

// Throws plexus::Error "<who>: ..." unless the colour image is a non-empty CV_8UC3, the depth is
// non-empty, both have the same size and intrinsics (within 1e-6), and the focal lengths are
// positive; the message gives both sizes and intrinsics.
void require_registered(const ColorImage& color, const DepthImage& depth, const std::string& who);

// Whether two intrinsics agree within 1e-6 (relative).
bool same_intrinsics(const PinholeIntrinsics& a, const PinholeIntrinsics& b);

// The depth as CV_32FC1 metres, 0 where there is no return (0, NaN), from CV_16UC1 (by its
// depth_scale) or CV_32FC1. Throws plexus::Error for another type or a non-positive scale.
cv::Mat depth_in_metres(const DepthImage& depth);

}  // namespace plexus
