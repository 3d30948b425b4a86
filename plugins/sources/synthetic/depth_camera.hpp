// depth_camera.hpp — the pieces every ray-cast depth camera of plexus shares: the pinhole
// camera and its pixel rays, ray/shape intersections, the screen-space bounding rectangle of a
// sphere, and the Kinect-like depth model that turns exact depths into the cloud a sensor
// reports (noise growing with z², depth steps, dropouts), seeded and counter-based.
//
// A static library (plexus_depth_camera) of the `synthetic` folder, linked by the `synthetic`
// source (scene.hpp, the Lola walk) and by `baxter_scene` (seed 001's dual-arm robot):
//
//   using namespace plexus::sources;
//   const PixelRays rays(PinholeCamera{});                       // 640×480, f = 525
//   std::vector<double> depth(rays.pixels(), kNoHit);            // nearest hit per pixel
//   const PixelRect rect = project_sphere(rays.camera(), centre, radius);
//   ... depth[v * width + u] = std::min(depth[...], intersect_sphere(o, rays.direction(u, v), r));
//   depth_to_points(rays, depth, DepthModel{}, frame, cloud, labels);
//
// The camera is a pinhole in the optical frame (x right, y down, z forward); a pixel (u, v)
// looks along (x_n, y_n, 1) with x_n = (u - cx) / fx, y_n = (v - cy) / fy, so the ray
// parameter of a hit is its depth z.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::sources {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Defaults: a Kinect / Xtion depth camera at VGA (the ROS defaults for that sensor).
struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
};

// How the rendered depth departs from the truth: Gaussian noise along z with sigma = k·z²
// (a structured-light sensor's random error grows with the square of depth, to about 4 cm at
// 5 m: Khoshelham & Elberink 2012, seed 000's reference [20] for its Xtion), then rounding of
// z to `resolution`; a pixel drops out (no return) with probability `dropout`.
struct DepthModel {
  double noise_k = 1.5e-3;    // 1/m; 0 = no noise
  double resolution = 1e-3;   // m; 0 = no quantisation
  double max_range = 8.0;     // m; deeper hits (and misses) are NaN
  double dropout = 0.0;       // probability that a pixel with a hit returns nothing
  std::uint64_t seed = 0;     // the noise of frame f depends on (seed, f) only
};

// The ray direction (x_n, y_n, 1) of every pixel of a camera, tabulated per column and row.
class PixelRays {
 public:
  explicit PixelRays(const PinholeCamera& camera);

  const PinholeCamera& camera() const { return camera_; }
  int width() const { return camera_.width; }
  int height() const { return camera_.height; }
  std::size_t pixels() const { return x_of_column_.size() * y_of_row_.size(); }
  double x(int u) const { return x_of_column_[static_cast<std::size_t>(u)]; }
  double y(int v) const { return y_of_row_[static_cast<std::size_t>(v)]; }
  Eigen::Vector3d direction(int u, int v) const { return {x(u), y(v), 1.0}; }

 private:
  PinholeCamera camera_;
  std::vector<double> x_of_column_;
  std::vector<double> y_of_row_;
};

// The bounding rectangle, in pixels, of what can show of a sphere in the image; empty (width
// or height ≤ 0) when the sphere is wholly behind the camera or off the image.
struct PixelRect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive
  bool empty() const { return u1 < u0 || v1 < v0; }
};
PixelRect project_sphere(const PinholeCamera& camera, const Eigen::Vector3d& center_in_camera,
                         double radius);
// The smallest rectangle holding both (either may be empty).
PixelRect bounding_union(const PixelRect& a, const PixelRect& b);

// Ray parameter (> 0) of the first hit of origin + s·direction with an object given in its
// own frame (centred at the origin, box and cylinder axes along the frame's axes), or
// +infinity when there is none.
double intersect_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                     const Eigen::Vector3d& half_extents);
double intersect_cylinder(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          double radius, double half_height);
double intersect_sphere(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double radius);
// The capsule of points within `radius` of the segment a–b (any frame, the ray's).
double intersect_capsule(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);

// Counter-based randomness (SplitMix64, Steele et al.): pure functions of their input, so the
// noise of pixel i in frame f depends on (seed, f, i) only. Inline: renderers draw several
// words per pixel.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
// A standard normal drawn from the 64-bit random word `bits` (Doornik's ziggurat).
double standard_normal(std::uint64_t bits);

// Exact depths (`depth`, one per pixel, row-major, +infinity where nothing was hit) to the
// cloud a depth camera reports under `model`: noise, rounding, dropouts, then back along the
// pixel's ray (x = x_n·z, y = y_n·z). `cloud` becomes organized width × height (NaN where no
// return); labels[i] becomes 0 where pixel i has no return. The result depends only on the
// arguments: `frame` seeds the noise together with model.seed.
void depth_to_points(const PixelRays& rays, const std::vector<double>& depth,
                     const DepthModel& model, std::uint64_t frame,
                     pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels);

}  // namespace plexus::sources
