// plexus/rgbd.hpp: registered colour + depth checks and depth in metres.
#include "plexus/rgbd.hpp"

#include <cmath>
#include <sstream>

#include <opencv2/core.hpp>

#include "plexus/error.hpp"

namespace plexus {
namespace {

std::string describe(const cv::Mat& m, const PinholeIntrinsics& k) {
  std::ostringstream s;
  s << m.cols << "x" << m.rows << ", fx " << k.fx << " fy " << k.fy << " cx " << k.cx << " cy "
    << k.cy;
  return s.str();
}

}  // namespace

bool same_intrinsics(const PinholeIntrinsics& a, const PinholeIntrinsics& b) {
  const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-6 * (1 + std::abs(x)); };
  return close(a.fx, b.fx) && close(a.fy, b.fy) && close(a.cx, b.cx) && close(a.cy, b.cy);
}

void require_registered(const ColorImage& color, const DepthImage& depth, const std::string& who) {
  if (color.image.empty() || color.image.type() != CV_8UC3)
    throw Error(who + ": the colour image is empty or not CV_8UC3 (BGR)");
  if (depth.depth.empty()) throw Error(who + ": the depth image is empty");
  if (color.image.size() != depth.depth.size() ||
      !same_intrinsics(color.intrinsics, depth.intrinsics))
    throw Error(who + ": the depth (" + describe(depth.depth, depth.intrinsics) +
                ") is not registered to the colour image (" +
                describe(color.image, color.intrinsics) +
                "): give a depth registered to the colour camera, same size and intrinsics");
  if (!(color.intrinsics.fx > 0 && color.intrinsics.fy > 0))
    throw Error(who + ": the focal lengths are not positive");
}

cv::Mat depth_in_metres(const DepthImage& depth) {
  cv::Mat m;
  if (depth.depth.type() == CV_16UC1) {
    if (!(depth.depth_scale > 0)) throw Error("the depth image's depth_scale is not positive");
    depth.depth.convertTo(m, CV_32F, 1.0 / depth.depth_scale);
  } else if (depth.depth.type() == CV_32FC1) {
    m = depth.depth.clone();
    cv::patchNaNs(m, 0.0);
  } else {
    throw Error("the depth image is neither CV_16UC1 nor CV_32FC1");
  }
  return m;
}

}  // namespace plexus
