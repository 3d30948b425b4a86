// plexus/types/images.hpp — depth and colour images with their pinhole intrinsics
// (port types "DepthImage" and "ColorImage").
//
//   plexus::DepthImage d;
//   d.depth = cv::Mat(480, 640, CV_16UC1);   // raw sensor units
//   d.depth_scale = 1000;                    // units per metre: millimetres
//   d.intrinsics = {525, 525, 319.5, 239.5};
//   double z = d.depth.at<uint16_t>(v, u) / d.depth_scale;   // metres; 0 = no return
//
// Pixel (u, v) with depth z is the camera-frame point ((u - cx) z / fx, (v - cy) z / fy, z)
// (seed 001, eq. 1); the camera frame is optical: x right, y down, z forward.
#pragma once

#include <string>

#include <opencv2/core/mat.hpp>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct PinholeIntrinsics {
  double fx = 0.0, fy = 0.0;  // focal lengths, pixels
  double cx = 0.0, cy = 0.0;  // principal point, pixels
};

struct DepthImage {
  cv::Mat depth;              // CV_16UC1 (units of 1 / depth_scale m) or CV_32FC1 (metres)
  double depth_scale = 1000;  // units per metre for CV_16UC1; ignored for CV_32FC1
  PinholeIntrinsics intrinsics;
  std::string frame_id = "camera";
  Stamp stamp;
};

struct ColorImage {
  cv::Mat image;  // CV_8UC3, BGR (OpenCV's order)
  PinholeIntrinsics intrinsics;
  std::string frame_id = "camera";
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::DepthImage, "DepthImage")
PLEXUS_PORT_TYPE(plexus::ColorImage, "ColorImage")
