// plugins/trackers/common/textured_room.hpp — a test scene the odometry trackers' tests share:
// a closed room of textured planes rendered exactly by ray casting, so a known camera motion
// gives registered colour and depth to estimate it from.
//
//   plexus::trackers::testing::TexturedRoom room;
//   plexus::ColorImage c;  plexus::DepthImage d;
//   room.render(world_from_camera, {525, 525, 319.5, 239.5}, 640, 480, c, d);
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "plexus/types/images.hpp"

namespace plexus::trackers::testing {

// A closed room of textured planes (camera optical axes: x right, y down, z forward), rendered
// exactly by ray casting: each pixel's depth is its ray's nearest plane, its grey level the
// plane's blurred random texture at the hit point (1 cm texels, wrapped).
class TexturedRoom {
 public:
  TexturedRoom() {
    texture_.create(1024, 1024, CV_8UC1);
    cv::RNG rng(7);
    rng.fill(texture_, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(texture_, texture_, cv::Size(0, 0), 2.0);
    cv::normalize(texture_, texture_, 0, 255, cv::NORM_MINMAX);
    // normal n, offset c (n·x = c), in-plane axes a, b, texture offset
    planes_ = {{{0, 0, 1}, 3.0, {1, 0, 0}, {0, 1, 0}, 0},
               {{1, 0, 0}, 3.0, {0, 0, 1}, {0, 1, 0}, 200},
               {{1, 0, 0}, -3.0, {0, 0, 1}, {0, 1, 0}, 400},
               {{0, 0, 1}, -3.0, {1, 0, 0}, {0, 1, 0}, 500},
               {{0, 1, 0}, 1.0, {1, 0, 0}, {0, 0, 1}, 600},
               {{0, 1, 0}, -1.5, {1, 0, 0}, {0, 0, 1}, 800}};
  }

  // The colour (BGR) and depth (CV_32FC1, metres) seen from world_from_camera.
  void render(const Eigen::Isometry3d& world_from_camera, const plexus::PinholeIntrinsics& k, int w,
              int h, plexus::ColorImage& color, plexus::DepthImage& depth) const {
    cv::Mat mapx(h, w, CV_32FC1), mapy(h, w, CV_32FC1), z(h, w, CV_32FC1);
    const Eigen::Vector3d o = world_from_camera.translation();
    const Eigen::Matrix3d R = world_from_camera.linear();
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector3d d = R * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
        double best = 1e9;
        const Plane* hit = nullptr;
        for (const Plane& p : planes_) {
          const double nd = p.n.dot(d);
          if (std::abs(nd) < 1e-12) continue;
          const double t = (p.c - p.n.dot(o)) / nd;
          if (t > 1e-6 && t < best) {
            best = t;
            hit = &p;
          }
        }
        const Eigen::Vector3d X = o + best * d;
        const double s = X.dot(hit->a) * 100.0 + hit->offset;
        const double q = X.dot(hit->b) * 100.0 + hit->offset;
        mapx.at<float>(v, u) = float(s - 1024.0 * std::floor(s / 1024.0));
        mapy.at<float>(v, u) = float(q - 1024.0 * std::floor(q / 1024.0));
        z.at<float>(v, u) = float(best);
      }
    cv::Mat gray;
    cv::remap(texture_, gray, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_WRAP);
    cv::cvtColor(gray, color.image, cv::COLOR_GRAY2BGR);
    color.intrinsics = k;
    depth.depth = z;
    depth.intrinsics = k;
  }

 private:
  struct Plane {
    Eigen::Vector3d n;
    double c;
    Eigen::Vector3d a, b;
    double offset;
  };
  cv::Mat texture_;
  std::vector<Plane> planes_;
};

}  // namespace plexus::trackers::testing
