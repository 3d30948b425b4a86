// dense_alignment.cpp — the direct photometric and depth alignment of dense_alignment.hpp
// (Kerl et al. 2013), visual_odometry's optional refinement of its feature fit (seed 002, IV).
#include "dense_alignment.hpp"

#include "visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <opencv2/imgproc.hpp>

namespace plexus::trackers {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Fills dx, dy (reused) with `fill`, then calls set(up, row, down, u, dx_row, dy_row) at every
// interior pixel.
template <class Set>
void differences(const cv::Mat& img, float fill, cv::Mat& dx, cv::Mat& dy, Set set) {
  dx.create(img.size(), CV_32F);
  dy.create(img.size(), CV_32F);
  dx.setTo(fill);
  dy.setTo(fill);
  for (int v = 1; v + 1 < img.rows; ++v) {
    float* x = dx.ptr<float>(v);
    float* y = dy.ptr<float>(v);
    for (int u = 1; u + 1 < img.cols; ++u)
      set(img.ptr<float>(v - 1), img.ptr<float>(v), img.ptr<float>(v + 1), u, x, y);
  }
}

// Central differences of a grey image (zero on the border).
void gradients(const cv::Mat& img, cv::Mat& gx, cv::Mat& gy) {
  differences(img, 0.0f, gx, gy,
              [](const float* up, const float* row, const float* down, int u, float* x, float* y) {
                x[u] = 0.5f * (row[u + 1] - row[u - 1]);
                y[u] = 0.5f * (down[u] - up[u]);
              });
}

// Whether depths a and b (both returns) lie on one surface.
inline bool same_surface(float a, float b, float jump) {
  return a > 0 && b > 0 && std::abs(a - b) <= jump * std::min(a, b);
}

// Central differences of a depth image, NaN unless both neighbours and the pixel are one surface.
void depth_gradients(const cv::Mat& depth, float jump, cv::Mat& dx, cv::Mat& dy) {
  differences(depth, kNaN, dx, dy,
              [jump](const float* up, const float* row, const float* down, int u, float* x,
                     float* y) {
                const float z = row[u];
                if (same_surface(z, row[u - 1], jump) && same_surface(z, row[u + 1], jump))
                  x[u] = 0.5f * (row[u + 1] - row[u - 1]);
                if (same_surface(z, up[u], jump) && same_surface(z, down[u], jump))
                  y[u] = 0.5f * (down[u] - up[u]);
              });
}

// Half the resolution by 2 × 2 means; depth averages the block's returns when they are one
// surface, else has none.
void half_depth(const cv::Mat& d, float jump, cv::Mat& out) {
  out.create(d.rows / 2, d.cols / 2, CV_32F);
  for (int v = 0; v < out.rows; ++v) {
    const float* a = d.ptr<float>(2 * v);
    const float* b = d.ptr<float>(2 * v + 1);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < out.cols; ++u) {
      const float z[4] = {a[2 * u], a[2 * u + 1], b[2 * u], b[2 * u + 1]};
      float lo = std::numeric_limits<float>::infinity(), hi = 0, sum = 0;
      int n = 0;
      for (float x : z)
        if (x > 0) {
          lo = std::min(lo, x);
          hi = std::max(hi, x);
          sum += x;
          ++n;
        }
      o[u] = n > 0 && hi - lo <= jump * lo ? sum / float(n) : 0.0f;
    }
  }
}

// Bilinear weights at (u, v), 0 ≤ u < cols − 1, 0 ≤ v < rows − 1.
struct Bilinear {
  int u0, v0;
  float w00, w01, w10, w11;
  Bilinear(float u, float v) {
    u0 = int(u);
    v0 = int(v);
    const float a = u - float(u0), b = v - float(v0);
    w00 = (1 - a) * (1 - b);
    w01 = a * (1 - b);
    w10 = (1 - a) * b;
    w11 = a * b;
  }
  float at(const cv::Mat& m) const {
    const float* r0 = m.ptr<float>(v0) + u0;
    const float* r1 = m.ptr<float>(v0 + 1) + u0;
    return w00 * r0[0] + w01 * r0[1] + w10 * r1[0] + w11 * r1[1];
  }
};

// Student-t scale of residuals r (Kerl et al. 2013, eq. 13): σ² = mean(r² (ν+1)/(ν + r²/σ²)).
double student_t_variance(const std::vector<float>& r, double nu) {
  if (r.empty()) return 1.0;
  double var = 0;
  for (float x : r) var += double(x) * x;
  var = std::max(var / double(r.size()), 1e-12);
  for (int it = 0; it < 5; ++it) {
    double sum = 0;
    for (float x : r) {
      const double x2 = double(x) * x;
      sum += x2 * (nu + 1.0) / (nu + x2 / var);
    }
    var = std::max(sum / double(r.size()), 1e-12);
  }
  return var;
}

struct KeyPoint {
  Eigen::Vector3f X;  // in the keyframe's camera frame
  float intensity;
  bool photometric;   // the keyframe's gradient is steep enough
};

// The keyframe's pixels with depth at one level, a regular subsample of at most max_points.
std::vector<KeyPoint> key_points(const DenseFrame::Level& L, const DenseAlignmentParams& p) {
  int valid = 0;
  for (int v = 1; v + 1 < L.depth.rows; ++v) {
    const float* z = L.depth.ptr<float>(v);
    for (int u = 1; u + 1 < L.depth.cols; ++u) valid += z[u] > 0 ? 1 : 0;
  }
  const int stride =
      std::max(1, int(std::ceil(std::sqrt(double(valid) / std::max(1, p.max_points)))));
  std::vector<KeyPoint> out;
  out.reserve(std::size_t(valid / (stride * stride) + 1));
  const float g2 = float(p.min_gradient * p.min_gradient);
  for (int v = 1; v + 1 < L.depth.rows; v += stride) {
    const float* z = L.depth.ptr<float>(v);
    const float* gray = L.gray.ptr<float>(v);
    const float* gx = L.gx.ptr<float>(v);
    const float* gy = L.gy.ptr<float>(v);
    for (int u = 1; u + 1 < L.depth.cols; u += stride) {
      if (!(z[u] > 0)) continue;
      KeyPoint kp;
      kp.X = Eigen::Vector3f(float((u - L.k.cx) / L.k.fx) * z[u],
                             float((v - L.k.cy) / L.k.fy) * z[u], z[u]);
      kp.intensity = gray[u];
      kp.photometric = gx[u] * gx[u] + gy[u] * gy[u] >= g2;
      out.push_back(kp);
    }
  }
  return out;
}

// A residual's Jacobian over a left perturbation (translation, rotation) of the point X it
// depends on by g = ∂r/∂X: [g, X × g].
Eigen::Matrix<float, 6, 1> jacobian(const Eigen::Vector3f& X, const Eigen::Vector3f& g) {
  const Eigen::Vector3f c = X.cross(g);
  Eigen::Matrix<float, 6, 1> J;
  for (int i = 0; i < 3; ++i) {
    J(i) = g(i);
    J(i + 3) = c(i);
  }
  return J;
}

}  // namespace

DenseFrame::DenseFrame(const cv::Mat& gray, const cv::Mat& depth, const PinholeIntrinsics& k,
                       const DenseAlignmentParams& params) {
  assign(gray, depth, k, params);
}

void DenseFrame::assign(const cv::Mat& gray, const cv::Mat& depth, const PinholeIntrinsics& k,
                        const DenseAlignmentParams& params) {
  int n = 1;
  for (int w = gray.cols, h = gray.rows; n < std::max(params.levels, params.finest_level + 1) &&
                                         w >= 32 && h >= 32;
       w /= 2, h /= 2)
    ++n;
  levels_.resize(std::size_t(n));
  const float jump = float(params.max_depth_jump);
  Level& base = levels_[0];
  gray.convertTo(base.gray, CV_32F);
  base.depth.create(depth.size(), CV_32F);
  const float lo = float(params.min_depth), hi = float(params.max_depth);
  for (int v = 0; v < depth.rows; ++v) {
    const float* in = depth.ptr<float>(v);
    float* out = base.depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) out[u] = in[u] >= lo && in[u] <= hi ? in[u] : 0.0f;
  }
  base.k = k;
  for (int i = 1; i < n; ++i) {
    const Level& fine = levels_[std::size_t(i - 1)];
    Level& coarse = levels_[std::size_t(i)];
    cv::resize(fine.gray, coarse.gray, cv::Size(fine.gray.cols / 2, fine.gray.rows / 2), 0, 0,
               cv::INTER_AREA);
    half_depth(fine.depth, jump, coarse.depth);
    coarse.k = {fine.k.fx / 2, fine.k.fy / 2, (fine.k.cx + 0.5) / 2 - 0.5,
                (fine.k.cy + 0.5) / 2 - 0.5};
  }
  for (Level& L : levels_) {
    gradients(L.gray, L.gx, L.gy);
    depth_gradients(L.depth, jump, L.dx, L.dy);
  }
}

DenseResult align_dense(const DenseFrame& key, const DenseFrame& current,
                        const Eigen::Isometry3d& start,
                        const Eigen::Matrix<double, 6, 6>& start_covariance,
                        const DenseAlignmentParams& params) {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  DenseResult result;
  const int coarsest = std::min({params.levels, key.size(), current.size()}) - 1;
  if (coarsest < params.finest_level) return result;
  const float jump = float(params.max_depth_jump);
  Eigen::Isometry3d current_from_key = start.inverse();
  // The prior in this parametrisation: current_from_key = start⁻¹ perturbed on the right by
  // −ε, ε the keyframe-frame perturbation of start, is a left perturbation δ = −Ad(start⁻¹) ε,
  // so its information is Ad(start)ᵀ Λ_ε Ad(start).
  Matrix6 prior = Matrix6::Zero();
  if (params.prior_weight > 0) {
    const Eigen::LDLT<Matrix6> cov(start_covariance);
    if (cov.info() == Eigen::Success) {
      const Matrix6 A = adjoint(start);
      prior = params.prior_weight * A.transpose() * cov.solve(Matrix6::Identity()) * A;
      if (!prior.allFinite()) prior.setZero();
    }
  }
  std::vector<float> r_photo, r_depth;
  std::vector<Eigen::Matrix<float, 6, 1>> j_photo, j_depth;
  for (int level = coarsest; level >= params.finest_level; --level) {
    const DenseFrame::Level& K = key.level(level);
    const DenseFrame::Level& C = current.level(level);
    const std::vector<KeyPoint> points = key_points(K, params);
    const float fx = float(C.k.fx), fy = float(C.k.fy), cx = float(C.k.cx), cy = float(C.k.cy);
    const float u_max = float(C.gray.cols - 2), v_max = float(C.gray.rows - 2);
    for (int it = 0; it < params.iterations; ++it) {
      const Eigen::Matrix3f R = current_from_key.linear().cast<float>();
      const Eigen::Vector3f t = current_from_key.translation().cast<float>();
      r_photo.clear();
      r_depth.clear();
      j_photo.clear();
      j_depth.clear();
      for (const KeyPoint& kp : points) {
        const Eigen::Vector3f X = R * kp.X + t;
        if (!(X.z() > 0.1f)) continue;
        const float iz = 1.0f / X.z();
        const float u = fx * X.x() * iz + cx, v = fy * X.y() * iz + cy;
        if (!(u >= 0 && v >= 0 && u < u_max && v < v_max)) continue;
        const Bilinear b(u, v);
        if (kp.photometric) {
          const float gu = b.at(C.gx) * fx * iz, gv = b.at(C.gy) * fy * iz;
          const Eigen::Vector3f g(gu, gv, -(gu * X.x() + gv * X.y()) * iz);
          j_photo.push_back(jacobian(X, g));
          r_photo.push_back(b.at(C.gray) - kp.intensity);
        }
        if (params.depth_weight <= 0) continue;
        const float* z0 = C.depth.ptr<float>(b.v0) + b.u0;
        const float* z1 = C.depth.ptr<float>(b.v0 + 1) + b.u0;
        if (!(same_surface(z0[0], z0[1], jump) && same_surface(z0[0], z1[0], jump) &&
              same_surface(z0[0], z1[1], jump)))
          continue;
        const float du = b.at(C.dx), dv = b.at(C.dy);
        if (!std::isfinite(du) || !std::isfinite(dv)) continue;
        // normalised by the depth noise at this range: σ_z = depth_noise · z²
        const float s = 1.0f / (float(params.depth_noise) * X.z() * X.z());
        const float gu = du * fx * iz, gv = dv * fy * iz;
        const Eigen::Vector3f g(s * gu, s * gv, s * (-(gu * X.x() + gv * X.y()) * iz - 1.0f));
        j_depth.push_back(jacobian(X, g));
        r_depth.push_back(s * (b.at(C.depth) - X.z()));
      }
      if (r_photo.size() + r_depth.size() < 100) return result;
      Matrix6 H = Matrix6::Zero();
      Vector6 g = Vector6::Zero();
      const auto accumulate = [&](const std::vector<float>& r,
                                  const std::vector<Eigen::Matrix<float, 6, 1>>& J,
                                  double weight) {
        if (r.empty() || weight <= 0) return;
        const double var = student_t_variance(r, params.student_nu);
        const double nu = params.student_nu;
        Eigen::Matrix<float, 6, 6> h = Eigen::Matrix<float, 6, 6>::Zero();
        Eigen::Matrix<float, 6, 1> b = Eigen::Matrix<float, 6, 1>::Zero();
        const float inv_var = float(1.0 / var), nu_f = float(nu), w_f = float(weight);
        for (std::size_t i = 0; i < r.size(); ++i) {
          const float w = w_f * (nu_f + 1.0f) / (nu_f + r[i] * r[i] * inv_var) * inv_var;
          const Eigen::Matrix<float, 6, 1> wj = w * J[i];
          for (int c = 0; c < 6; ++c) h.col(c).tail(6 - c) += wj.tail(6 - c) * J[i](c);
          b += wj * r[i];
        }
        H += h.selfadjointView<Eigen::Lower>().toDenseMatrix().cast<double>();
        g += b.cast<double>();
      };
      accumulate(r_photo, j_photo, 1.0);
      accumulate(r_depth, j_depth, params.depth_weight);
      if (params.prior_weight > 0) {
        // the prior's residual: current_from_key ≈ exp(δ₀) · start⁻¹
        const Eigen::Isometry3d off = current_from_key * start;
        Vector6 d0;
        d0.head<3>() = off.translation();
        const Eigen::AngleAxisd aa(off.linear());
        d0.tail<3>() = aa.angle() * aa.axis();
        H += prior;
        g += prior * d0;
      }
      const Eigen::LDLT<Matrix6> ldlt(H);
      if (ldlt.info() != Eigen::Success) return result;
      const Vector6 delta = -ldlt.solve(g);
      if (!delta.allFinite()) return result;
      current_from_key = exp_left(delta) * current_from_key;
      ++result.iterations;
      result.points = int(r_photo.size() + r_depth.size());
      if (delta.head<3>().norm() < 1e-5 && delta.tail<3>().norm() < 1e-5) break;
    }
  }
  const Eigen::Isometry3d key_from_current = current_from_key.inverse();
  const Eigen::Isometry3d change = start.inverse() * key_from_current;
  if (change.translation().norm() > params.max_translation_change ||
      Eigen::AngleAxisd(change.linear()).angle() > params.max_rotation_change)
    return result;
  result.key_from_current = key_from_current;
  result.ok = key_from_current.matrix().allFinite();
  return result;
}

}  // namespace plexus::trackers
