// Drawing seed 001's self-identification (robot_render.hpp).
#include "robot_render.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "plexus/error.hpp"

namespace plexus::sinks {
namespace {

bool project(const Eigen::Vector3f& p, const PinholeIntrinsics& k, cv::Point& out) {
  if (!(p.z() > 1e-3f) || !p.allFinite()) return false;
  out = cv::Point(int(std::lround(k.fx * p.x() / p.z() + k.cx)),
                  int(std::lround(k.fy * p.y() / p.z() + k.cy)));
  return true;
}

}  // namespace

cv::Scalar category_colour(std::uint32_t category) {
  namespace c = robot_category;
  switch (category) {
    case c::robot: return {40, 120, 240};           // orange: the robot (P_r)
    case c::obstacle_left: return {60, 200, 60};    // green: obstacles (the seed's Fig. 11)
    case c::obstacle_right: return {30, 150, 30};
    case c::obstacle_both: return {120, 230, 120};
    case c::operated: return {220, 120, 30};        // blue: the operated object (P_d)
    case c::other: return {150, 190, 190};          // pale: the rest of the ROI
    default: return {0, 0, 0};
  }
}

cv::Mat render_robot(const RobotScene& scene, const PinholeIntrinsics& k) {
  const auto& points = scene.cloud.points;
  if (points.height <= 1)
    throw Error("render_robot_png needs the organized camera cloud (width x height), got " +
                std::to_string(points.size()) + " unorganized points");
  if (scene.roi_of_point && scene.roi_of_point->size() != points.size())
    throw Error("render_robot_png: the index map covers " +
                std::to_string(scene.roi_of_point->size()) + " points but the cloud has " +
                std::to_string(points.size()));
  cv::Mat img(int(points.height), int(points.width), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const std::size_t i = std::size_t(v) * points.width + std::size_t(u);
      const auto& p = points[i];
      if (!std::isfinite(p.z)) continue;
      // Outside the ROI: grey by depth, 0.5 m light to 4 m dark.
      const int grey = int(std::clamp(200.0 - 40.0 * (p.z - 0.5), 40.0, 200.0));
      cv::Vec3b colour(grey, grey, grey);
      if (scene.categories && scene.roi_of_point) {
        const std::int32_t r = (*scene.roi_of_point)[i];
        if (r >= 0) {
          if (std::size_t(r) >= scene.categories->size())
            throw Error("render_robot_png: the index map sends point " + std::to_string(i) +
                        " beyond the " + std::to_string(scene.categories->size()) +
                        " categories");
          const cv::Scalar c = category_colour((*scene.categories)[std::size_t(r)]);
          colour = cv::Vec3b(uchar(c[0]), uchar(c[1]), uchar(c[2]));
        }
      }
      img.at<cv::Vec3b>(v, u) = colour;
    }
  if (scene.spheres)
    for (const auto& chain : scene.spheres->chains)
      for (std::size_t s = 0; s < chain.centres.size(); ++s) {
        cv::Point c;
        if (chain.radii[s] <= 0.0f || !project(chain.centres[s], k, c)) continue;
        const int r = std::max(1, int(std::lround(k.fx * chain.radii[s] / chain.centres[s].z())));
        cv::circle(img, c, r, chain.movable[s] ? cv::Scalar(255, 255, 255) : cv::Scalar(160, 160, 160),
                   1, cv::LINE_AA);
      }
  if (scene.skeleton)
    for (const auto& chain : scene.skeleton->chains) {
      for (std::size_t j = 0; j + 1 < chain.joints.size(); ++j) {
        cv::Point a, b;
        if (project(chain.joints[j], k, a) && project(chain.joints[j + 1], k, b))
          cv::line(img, a, b, cv::Scalar(30, 30, 200), 2, cv::LINE_AA);
      }
      for (const auto& x : chain.points) {
        cv::Point c;
        if (project(x, k, c)) cv::circle(img, c, 2, cv::Scalar(30, 30, 200), cv::FILLED);
      }
    }
  if (scene.collisions)
    for (const auto& arm : scene.collisions->arms) {
      if (!arm.nearest) continue;
      const auto& n = *arm.nearest;
      cv::Point cr, co, tip;
      if (!project(n.p_cr, k, cr) || !project(n.p_co_filtered, k, co)) continue;
      cv::line(img, cr, co, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
      cv::circle(img, cr, 4, cv::Scalar(255, 0, 255), cv::FILLED, cv::LINE_AA);
      cv::circle(img, co, 4, cv::Scalar(255, 255, 0), cv::FILLED, cv::LINE_AA);
      // ẋ_o drawn as where p_cr would be after 0.5 s.
      if (n.velocity.norm() > 1e-4f && project(n.p_cr + 0.5f * n.velocity, k, tip))
        cv::arrowedLine(img, cr, tip, cv::Scalar(0, 255, 255), 2, cv::LINE_AA, 0, 0.25);
      char text[64];
      std::snprintf(text, sizeof text, "%s %.3f m", arm.chain.c_str(), double(n.distance));
      cv::putText(img, text, co + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
    }
  const char* names[] = {"robot", "obstacle L", "obstacle R", "both", "operated", "other"};
  for (int c = 1; c <= 6; ++c) {
    const cv::Point at(8, 8 + 16 * c);
    cv::rectangle(img, at + cv::Point(0, -10), at + cv::Point(10, 0), category_colour(std::uint32_t(c)),
                  cv::FILLED);
    cv::putText(img, names[c - 1], at + cv::Point(14, 0), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace plexus::sinks
