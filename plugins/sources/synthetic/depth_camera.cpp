// depth_camera.cpp — pixel rays, ray/shape intersections, bounding rectangles and the
// Kinect-like depth model shared by the ray-cast sources (depth_camera.hpp).
#include "depth_camera.hpp"

#include <algorithm>
#include <cmath>

namespace plexus::sources {

namespace {

constexpr double kInf = kNoHit;

// A standard normal drawn from the 64-bit random word `bits`, by Doornik's ziggurat (ZIGNOR,
// "An improved ziggurat method to generate normal random samples", 2005): 128 layers of equal
// area; about 99 % of draws end at the first comparison, the others draw more words by
// rehashing `bits`, so the result stays a pure function of it.
class Ziggurat {
 public:
  Ziggurat() {
    double f = std::exp(-0.5 * kR * kR);
    x_[0] = kV / f;  // the bottom layer: the rectangle below R plus the tail, as one block
    x_[1] = kR;
    x_[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x_[i] = std::sqrt(-2.0 * std::log(kV / x_[i - 1] + f));
      f = std::exp(-0.5 * x_[i] * x_[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio_[i] = x_[i + 1] / x_[i];
  }

  double operator()(std::uint64_t bits) const {
    for (;;) {
      const int layer = static_cast<int>(bits & (kLayers - 1));
      const double u = 2.0 * uniform(bits) - 1.0;
      if (std::abs(u) < ratio_[layer]) return u * x_[layer];  // inside the layer's core
      if (layer == 0) return tail(splitmix64(bits), u < 0.0);
      const double x = u * x_[layer];
      const double f0 = std::exp(-0.5 * (x_[layer] * x_[layer] - x * x));
      const double f1 = std::exp(-0.5 * (x_[layer + 1] * x_[layer + 1] - x * x));
      bits = splitmix64(bits);
      if (f1 + uniform(bits) * (f0 - f1) < 1.0) return x;  // under the density in the wedge
      bits = splitmix64(bits);
    }
  }

 private:
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer

  // Uniform in (0, 1) from the top 53 bits (the layer uses the low 7).
  static double uniform(std::uint64_t bits) {
    return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  // Marsaglia's tail beyond R.
  static double tail(std::uint64_t bits, bool negative) {
    for (;;) {
      const double x = std::log(uniform(bits)) / kR;
      bits = splitmix64(bits);
      const double y = std::log(uniform(bits));
      bits = splitmix64(bits);
      if (-2.0 * y >= x * x) return negative ? x - kR : kR - x;
    }
  }

  double x_[kLayers + 1];
  double ratio_[kLayers];
};

// Uniform in [0, 1) from the top 53 bits of a random word.
double unit_uniform(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);
}

// Separates the dropout draws from the noise draws of the same pixel.
constexpr std::uint64_t kDropoutStream = 0xD1B54A32D192ED03ULL;

// One axis of the image: the range of normalised coordinates x/z covered by a circle of
// radius r centred at (a, z) in the plane of that axis and the optical axis, seen from the
// origin (requires z > r: the circle lies in front of the camera).
void tangent_range(double a, double z, double r, double& lo, double& hi) {
  const double centre = std::atan2(a, z);
  const double half = std::asin(std::min(1.0, r / std::hypot(a, z)));
  lo = std::tan(centre - half);
  hi = std::tan(centre + half);
}

}  // namespace

double standard_normal(std::uint64_t bits) {
  static const Ziggurat ziggurat;
  return ziggurat(bits);
}

PixelRays::PixelRays(const PinholeCamera& camera) : camera_(camera) {
  x_of_column_.resize(static_cast<std::size_t>(camera.width));
  y_of_row_.resize(static_cast<std::size_t>(camera.height));
  for (int u = 0; u < camera.width; ++u) x_of_column_[u] = (u - camera.cx) / camera.fx;
  for (int v = 0; v < camera.height; ++v) y_of_row_[v] = (v - camera.cy) / camera.fy;
}

PixelRect project_sphere(const PinholeCamera& camera, const Eigen::Vector3d& c, double radius) {
  PixelRect rect;
  if (c.z() + radius <= 0.0) return rect;  // wholly behind the camera
  double x_lo, x_hi, y_lo, y_hi;
  if (c.z() <= radius) {
    // The sphere reaches the image plane's side of the camera: its outline is unbounded.
    rect = {0, 0, camera.width - 1, camera.height - 1};
    return rect;
  }
  tangent_range(c.x(), c.z(), radius, x_lo, x_hi);
  tangent_range(c.y(), c.z(), radius, y_lo, y_hi);
  // A pixel (u, v) is covered when its ray's x_n lies in [x_lo, x_hi]; widen by one pixel
  // against rounding.
  const double u0 = std::floor(camera.cx + camera.fx * x_lo) - 1.0;
  const double u1 = std::ceil(camera.cx + camera.fx * x_hi) + 1.0;
  const double v0 = std::floor(camera.cy + camera.fy * y_lo) - 1.0;
  const double v1 = std::ceil(camera.cy + camera.fy * y_hi) + 1.0;
  rect.u0 = static_cast<int>(std::clamp(u0, 0.0, static_cast<double>(camera.width)));
  rect.u1 = static_cast<int>(std::clamp(u1, -1.0, static_cast<double>(camera.width - 1)));
  rect.v0 = static_cast<int>(std::clamp(v0, 0.0, static_cast<double>(camera.height)));
  rect.v1 = static_cast<int>(std::clamp(v1, -1.0, static_cast<double>(camera.height - 1)));
  return rect;
}

double intersect_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& half) {
  // Slabs (Kay & Kajiya): the ray is inside the box between the latest entry and the
  // earliest exit over the three axes.
  double enter = -kInf, leave = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(o[i]) > half[i]) return kInf;
      continue;
    }
    double t0 = (-half[i] - o[i]) / d[i];
    double t1 = (half[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
  }
  if (leave < enter || leave <= 0.0) return kInf;
  return enter > 0.0 ? enter : leave;
}

double intersect_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double radius,
                          double half_height) {
  double best = kInf;
  // The side: |(o + s·d)_xy| = radius, between the caps.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - radius * radius;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double root = std::sqrt(disc);
      for (const double s : {(-b - root) / a, (-b + root) / a}) {
        if (s > 0.0 && s < best && std::abs(o.z() + s * d.z()) <= half_height) best = s;
      }
    }
  }
  // The caps: z = ±half_height, inside the radius.
  if (std::abs(d.z()) > 1e-15) {
    for (const double z : {-half_height, half_height}) {
      const double s = (z - o.z()) / d.z();
      if (s <= 0.0 || s >= best) continue;
      const double x = o.x() + s * d.x(), y = o.y() + s * d.y();
      if (x * x + y * y <= radius * radius) best = s;
    }
  }
  return best;
}

PixelRect bounding_union(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.u0, b.u0), std::min(a.v0, b.v0), std::max(a.u1, b.u1),
          std::max(a.v1, b.v1)};
}

double intersect_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double radius) {
  const double a = d.squaredNorm();
  const double b = o.dot(d);
  const double c = o.squaredNorm() - radius * radius;
  const double disc = b * b - a * c;
  if (disc < 0.0) return kInf;
  const double root = std::sqrt(disc);
  const double near = (-b - root) / a;
  if (near > 0.0) return near;
  const double far = (-b + root) / a;
  return far > 0.0 ? far : kInf;
}

double intersect_capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  // The union of the side of the finite cylinder and the two end spheres: from outside, the
  // first hit is the earliest of their first hits, and a ray entering the finite cylinder
  // through an end disc has entered that end's sphere before.
  double best = std::min(intersect_sphere(o - a, d, radius), intersect_sphere(o - b, d, radius));
  const Eigen::Vector3d axis = b - a;
  const Eigen::Vector3d oa = o - a;
  const double axis2 = axis.squaredNorm();
  const double axis_d = axis.dot(d);
  const double axis_o = axis.dot(oa);
  // Distance to the axis line squared, times |axis|², equals radius²·|axis|² at a hit.
  const double qa = axis2 * d.squaredNorm() - axis_d * axis_d;
  const double qb = axis2 * d.dot(oa) - axis_o * axis_d;
  const double qc = axis2 * oa.squaredNorm() - axis_o * axis_o - radius * radius * axis2;
  const double disc = qb * qb - qa * qc;
  if (qa > 1e-15 && disc >= 0.0) {
    const double s = (-qb - std::sqrt(disc)) / qa;
    const double along = axis_o + s * axis_d;  // |axis| times the hit's position on the axis
    if (s > 0.0 && s < best && along > 0.0 && along < axis2) best = s;
  }
  return best;
}

void depth_to_points(const PixelRays& rays, const std::vector<double>& depth,
                     const DepthModel& model, std::uint64_t frame,
                     pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels) {
  // Noise along z with sigma = k·z², rounding to the depth resolution, then back along the
  // pixel's ray (x = x_n·z, y = y_n·z) as a depth camera reports it.
  const int width = rays.width(), height = rays.height();
  const std::size_t n = rays.pixels();
  cloud.resize(n);
  cloud.width = static_cast<std::uint32_t>(width);
  cloud.height = static_cast<std::uint32_t>(height);
  cloud.is_dense = false;
  labels.resize(n, 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double steps_per_metre = model.resolution > 0.0 ? 1.0 / model.resolution : 0.0;
  const std::uint64_t frame_key = splitmix64(model.seed ^ splitmix64(frame));
  const std::uint64_t dropout_key = splitmix64(frame_key ^ kDropoutStream);
  for (int v = 0; v < height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      const std::size_t i = row + u;
      pcl::PointXYZ& p = cloud.points[i];
      double z = depth[i];
      if (!(z <= model.max_range) ||
          (model.dropout > 0.0 && unit_uniform(splitmix64(dropout_key + i)) < model.dropout)) {
        p.x = p.y = p.z = nan;
        labels[i] = 0;
        continue;
      }
      if (model.noise_k > 0.0)
        z += model.noise_k * z * z * standard_normal(splitmix64(frame_key + i));
      // Truncation of z / step + 1/2 rounds to nearest for z > 0; z <= 0 becomes NaN below.
      if (steps_per_metre > 0.0)
        z = static_cast<double>(static_cast<std::int64_t>(z * steps_per_metre + 0.5)) *
            model.resolution;
      if (!(z > 0.0)) {
        p.x = p.y = p.z = nan;
        labels[i] = 0;
        continue;
      }
      p.x = static_cast<float>(rays.x(u) * z);
      p.y = static_cast<float>(rays.y(v) * z);
      p.z = static_cast<float>(z);
    }
  }
}

}  // namespace plexus::sources
