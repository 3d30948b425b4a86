// visual_odometry.cpp — the keyframe visual odometry of seed 002, IV and its RANSAC rigid fit.
//
//   plexus::trackers::VisualOdometry vo(params);
//   for (each frame) pose = vo.process(gray, depth_in_metres(depth), depth.intrinsics).odom_from_camera;
#include "visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "plexus/error.hpp"

namespace plexus::trackers {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

bool collinear(const std::vector<Eigen::Vector3d>& p, const std::vector<int>& idx) {
  for (std::size_t i = 2; i < idx.size(); ++i) {
    const Eigen::Vector3d a = p[idx[1]] - p[idx[0]];
    const Eigen::Vector3d b = p[idx[i]] - p[idx[0]];
    if (a.cross(b).norm() > 1e-6) return false;
  }
  return true;
}

// Indices of the pairs within `threshold` of T, and the sum of their squared residuals.
std::vector<int> inliers_of(const std::vector<Eigen::Vector3d>& from,
                            const std::vector<Eigen::Vector3d>& to, const Eigen::Isometry3d& T,
                            double threshold, double& sum_sq) {
  std::vector<int> in;
  sum_sq = 0;
  const double t2 = threshold * threshold;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double r2 = (T * from[i] - to[i]).squaredNorm();
    if (r2 <= t2) {
      in.push_back(int(i));
      sum_sq += r2;
    }
  }
  return in;
}

}  // namespace

bool fit_rigid(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
               const std::vector<int>& idx, Eigen::Isometry3d& to_from_from) {
  if (idx.size() < 3 || collinear(from, idx) || collinear(to, idx)) return false;
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (int i : idx) {
    cf += from[i];
    ct += to[i];
  }
  cf /= double(idx.size());
  ct /= double(idx.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int i : idx) H += (from[i] - cf) * (to[i] - ct).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  to_from_from = Eigen::Isometry3d::Identity();
  to_from_from.linear() = R;
  to_from_from.translation() = ct - R * cf;
  return to_from_from.matrix().allFinite();
}

RigidRansacResult ransac_rigid(const std::vector<Eigen::Vector3d>& from,
                               const std::vector<Eigen::Vector3d>& to,
                               const RigidRansacParams& params) {
  RigidRansacResult result;
  const int n = int(std::min(from.size(), to.size()));
  if (n < std::max(3, params.min_inliers)) return result;
  std::mt19937_64 rng(params.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Eigen::Isometry3d best;
  std::size_t best_count = 0;
  double best_sq = std::numeric_limits<double>::infinity();
  for (int it = 0; it < params.iterations; ++it) {
    std::vector<int> sample{pick(rng), pick(rng), pick(rng)};
    if (sample[0] == sample[1] || sample[0] == sample[2] || sample[1] == sample[2]) continue;
    Eigen::Isometry3d T;
    if (!fit_rigid(from, to, sample, T)) continue;
    double sq = 0;
    const std::size_t count = inliers_of(from, to, T, params.inlier_threshold, sq).size();
    if (count > best_count || (count == best_count && sq < best_sq)) {
      best_count = count;
      best_sq = sq;
      best = T;
    }
  }
  if (int(best_count) < params.min_inliers) return result;
  Eigen::Isometry3d T = best;
  std::vector<int> in;
  for (int round = 0; round < 2; ++round) {
    double sq = 0;
    in = inliers_of(from, to, T, params.inlier_threshold, sq);
    if (int(in.size()) < params.min_inliers || !fit_rigid(from, to, in, T)) return result;
  }
  double sq = 0;
  in = inliers_of(from, to, T, params.inlier_threshold, sq);
  if (int(in.size()) < params.min_inliers) return result;

  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
  double sum_sq = 0;
  for (int i : in) {
    const Eigen::Vector3d q = T * from[i];
    sum_sq += (q - to[i]).squaredNorm();
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() = -skew(q);
    info += J.transpose() * J;
  }
  const double dof = std::max(1.0, 3.0 * double(in.size()) - 6.0);
  const double sigma2 = std::max(sum_sq / dof, 1e-6);  // floor: 1 mm per coordinate
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(info);
  result.covariance = sigma2 * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  result.covariance = 0.5 * (result.covariance + result.covariance.transpose()).eval();
  result.ok = result.covariance.allFinite();
  result.to_from_from = T;
  result.inliers = std::move(in);
  result.rms = std::sqrt(sum_sq / double(result.inliers.size()));
  return result;
}

namespace {

// The covariance of a back-projected point p: σ_z = depth_noise·z² along its ray, z·σ_px/f across.
Eigen::Matrix3d point_covariance(const Eigen::Vector3d& p, const PinholeIntrinsics& k,
                                 const DepthNoiseModel& noise) {
  const double z = p.z();
  const Eigen::Vector3d ray = p.normalized();
  const double along = noise.depth_noise * z * z;
  const double across = z * noise.pixel_noise / (0.5 * (k.fx + k.fy));
  return across * across * Eigen::Matrix3d::Identity() +
         (along * along - across * across) * ray * ray.transpose();
}

}  // namespace

RefinedFit refine_by_depth_noise(const std::vector<Eigen::Vector3d>& from,
                                 const std::vector<Eigen::Vector3d>& to,
                                 const PinholeIntrinsics& k, const Eigen::Isometry3d& start,
                                 const std::vector<int>& use, int iterations, double chi2,
                                 int min_inliers, const DepthNoiseModel& noise) {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  RefinedFit fit;
  const int n_all = int(std::min(from.size(), to.size()));
  std::vector<Eigen::Matrix3d> to_cov(n_all), from_cov(n_all);
  for (int i = 0; i < n_all; ++i) {
    to_cov[i] = point_covariance(to[i], k, noise);
    from_cov[i] = point_covariance(from[i], k, noise);
  }
  Eigen::Isometry3d T = start;
  // information of pair i's residual under T: (R Σ_from Rᵀ + Σ_to)⁻¹
  const auto information = [&](int i) {
    const Eigen::Matrix3d R = T.linear();
    return Eigen::Matrix3d((R * from_cov[i] * R.transpose() + to_cov[i]).inverse());
  };
  Matrix6 H;
  Eigen::Matrix<double, 6, 1> g;
  const auto normal_equations = [&](const std::vector<int>& set, double& sq) {
    H.setZero();
    g.setZero();
    sq = 0;
    for (int i : set) {
      const Eigen::Vector3d q = T * from[i];
      const Eigen::Vector3d r = q - to[i];
      const Eigen::Matrix3d W = information(i);
      Eigen::Matrix<double, 3, 6> J;
      J << Eigen::Matrix3d::Identity(), -skew(q);
      const double m2 = r.dot(W * r);
      const double w = m2 <= 1.0 ? 1.0 : 1.0 / std::sqrt(m2);  // Huber at 1 σ
      H += w * J.transpose() * W * J;
      g += w * J.transpose() * W * r;
      sq += w * m2;
    }
  };
  double sq = 0;
  for (int it = 0; it < iterations; ++it) {
    normal_equations(use, sq);
    const Eigen::LDLT<Matrix6> ldlt(H);
    if (ldlt.info() != Eigen::Success) return fit;
    const Eigen::Matrix<double, 6, 1> delta = -ldlt.solve(g);
    if (!delta.allFinite()) return fit;
    T = exp_left(delta) * T;
    if (delta.norm() < 1e-10) break;
  }
  double sum_sq = 0;
  for (int i = 0; i < n_all; ++i) {
    const Eigen::Vector3d r = T * from[i] - to[i];
    const double m2 = r.dot(information(i) * r);
    if (!(m2 <= chi2)) continue;
    fit.inliers.push_back(i);
    sum_sq += m2;
  }
  const int n = int(fit.inliers.size());
  if (n < std::max(3, min_inliers)) return fit;
  normal_equations(fit.inliers, sq);
  const double dof = std::max(1.0, 3.0 * n - 6.0);
  // floor: a tenth of the model's noise, so a lucky fit is not taken for a perfect one
  const double sigma2 = std::max(sq / dof, 0.01);
  const Eigen::LDLT<Matrix6> ldlt(H);
  fit.covariance = sigma2 * ldlt.solve(Matrix6::Identity());
  fit.covariance = 0.5 * (fit.covariance + fit.covariance.transpose()).eval();
  fit.rms_mahalanobis = std::sqrt(sum_sq / (3.0 * n));
  fit.to_from_from = T;
  fit.ok = fit.covariance.allFinite() && T.matrix().allFinite();
  return fit;
}

Eigen::Isometry3d exp_left(const Eigen::Matrix<double, 6, 1>& delta) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = delta.head<3>();
  const double angle = delta.tail<3>().norm();
  if (angle > 0)
    step.linear() = Eigen::AngleAxisd(angle, delta.tail<3>() / angle).toRotationMatrix();
  return step;
}

Eigen::Matrix<double, 6, 6> adjoint(const Eigen::Isometry3d& T) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d R = T.linear();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = skew(T.translation()) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

VisualOdometry::VisualOdometry(const VisualOdometryParams& params)
    : params_(params), pose_(params.initial), key_pose_(params.initial) {}

bool VisualOdometry::back_project(const cv::Mat& depth, const PinholeIntrinsics& k,
                                  cv::Point2f px, Eigen::Vector3d& p) const {
  const int u = int(std::lround(px.x)), v = int(std::lround(px.y));
  if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return false;
  const double z = depth.at<float>(v, u);
  if (!(z >= params_.min_depth && z <= params_.max_depth)) return false;
  if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return false;
  const double jump = params_.depth_edge * z;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du)
      if (!(std::abs(depth.at<float>(v + dv, u + du) - z) <= jump)) return false;
  p = Eigen::Vector3d((px.x - k.cx) * z / k.fx, (px.y - k.cy) * z / k.fy, z);
  return true;
}

void VisualOdometry::refill(const cv::Mat& gray, VoFrame& f) {
  if (int(tracks_.size()) >= params_.refill_below) return;
  const int wanted = params_.max_features - int(tracks_.size());
  if (wanted <= 0) return;
  cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(255));
  for (const Track& t : tracks_)
    cv::circle(mask, t.px, int(std::ceil(params_.min_distance)), cv::Scalar(0), cv::FILLED);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray, corners, wanted, params_.quality_level, params_.min_distance,
                          mask);
  for (const cv::Point2f& c : corners) {
    Track t;
    t.px = c;
    tracks_.push_back(t);
  }
  f.detected = int(corners.size());
}

void VisualOdometry::make_keyframe(const cv::Mat& depth, const PinholeIntrinsics& k) {
  key_pose_ = pose_;
  std::swap(key_dense_, dense_);  // the two frames' buffers serve in turn
  key_covariance_ = covariance_;
  for (Track& t : tracks_) t.has_key = back_project(depth, k, t.px, t.key_point);
  ++keyframes_;
}

VoFrame VisualOdometry::process(const cv::Mat& gray, const cv::Mat& depth,
                                const PinholeIntrinsics& k) {
  if (gray.type() != CV_8UC1 || depth.type() != CV_32FC1 || gray.size() != depth.size())
    throw Error("visual odometry needs a CV_8UC1 image and a CV_32FC1 depth of the same size, "
                "got an image of " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                " and a depth of " + std::to_string(depth.cols) + "x" +
                std::to_string(depth.rows));
  VoFrame f;
  ++frame_;
  // One pyramid per frame, kept for the next: LK forward and backward share it.
  // The window covers the same field of view at any resolution: `window` px at 640 px wide.
  const int half_window =
      std::max(2, int(std::lround((params_.window * gray.cols / 640.0 - 1.0) / 2.0)));
  const cv::Size win(2 * half_window + 1, 2 * half_window + 1);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(gray, pyramid, win, params_.pyramid_levels);
  if (params_.dense.levels > 0) dense_.assign(gray, depth, k, params_.dense);
  if (previous_.empty()) {
    refill(gray, f);
    make_keyframe(depth, k);
    previous_ = std::move(pyramid);
    f.odom_from_camera = pose_;
    f.tracks = int(tracks_.size());
    f.new_keyframe = true;
    for (const Track& t : tracks_) f.viable += t.has_key ? 1 : 0;
    return f;
  }

  if (!tracks_.empty()) {
    std::vector<cv::Point2f> p0, p1, back;
    p0.reserve(tracks_.size());
    for (const Track& t : tracks_) p0.push_back(t.px);
    std::vector<uchar> forward_ok, backward_ok;
    std::vector<float> error;
    const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::calcOpticalFlowPyrLK(previous_, pyramid, p0, p1, forward_ok, error, win,
                             params_.pyramid_levels, stop);
    cv::calcOpticalFlowPyrLK(pyramid, previous_, p1, back, backward_ok, error, win,
                             params_.pyramid_levels, stop);
    std::vector<Track> kept;
    std::vector<cv::Point2f> from_px, to_px;
    const double fb2 = params_.fb_threshold * params_.fb_threshold;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      const cv::Point2f d = back[i] - p0[i];
      if (!forward_ok[i] || !backward_ok[i] || d.dot(d) > fb2) continue;
      if (p1[i].x < 0 || p1[i].y < 0 || p1[i].x > gray.cols - 1 || p1[i].y > gray.rows - 1)
        continue;
      Track t = tracks_[i];
      t.px = p1[i];
      kept.push_back(t);
      from_px.push_back(p0[i]);
      to_px.push_back(p1[i]);
    }
    if (kept.size() >= 8) {
      std::vector<uchar> mask;
      const cv::Mat F = cv::findFundamentalMat(from_px, to_px, cv::FM_RANSAC,
                                               params_.f_threshold, 0.99, mask);
      if (!F.empty() && mask.size() == kept.size()) {
        std::vector<Track> consistent;
        for (std::size_t i = 0; i < kept.size(); ++i)
          if (mask[i]) consistent.push_back(kept[i]);
        kept.swap(consistent);
      }
    }
    tracks_.swap(kept);
  }

  std::vector<Eigen::Vector3d> current, key;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Eigen::Vector3d p;
    if (!tracks_[i].has_key || !back_project(depth, k, tracks_[i].px, p)) continue;
    current.push_back(p);
    key.push_back(tracks_[i].key_point);
    which.push_back(i);
  }
  RigidRansacParams rp = params_.rigid;
  rp.seed = params_.rigid.seed + frame_;
  const RigidRansacResult fit = ransac_rigid(current, key, rp);
  if (fit.ok) {
    Eigen::Isometry3d key_from_current = fit.to_from_from;
    Eigen::Matrix<double, 6, 6> relative_covariance = fit.covariance;
    std::vector<int> inliers = fit.inliers;
    if (params_.refine_iterations > 0) {
      const RefinedFit refined = refine_by_depth_noise(
          current, key, k, fit.to_from_from, fit.inliers, params_.refine_iterations, params_.chi2,
          params_.rigid.min_inliers, params_.noise);
      if (refined.ok) {
        key_from_current = refined.to_from_from;
        relative_covariance = refined.covariance;
        inliers = refined.inliers;
      }
    }
    if (params_.dense.levels > 0 && !key_dense_.empty()) {
      const DenseResult aligned = align_dense(key_dense_, dense_, key_from_current,
                                              relative_covariance, params_.dense);
      if (aligned.ok) key_from_current = aligned.key_from_current;
      f.dense = aligned.ok;
    }
    pose_ = key_pose_ * key_from_current;
    const Eigen::Matrix<double, 6, 6> A = adjoint(key_pose_);
    covariance_ = key_covariance_ + A * relative_covariance * A.transpose();
    std::vector<bool> inlier(current.size(), false);
    for (int i : inliers) inlier[i] = true;
    for (std::size_t j = 0; j < which.size(); ++j)
      if (!inlier[j]) tracks_[which[j]].has_key = false;
    f.inliers = int(inliers.size());
    f.rms = fit.rms;
  } else {
    f.failed = true;
  }
  for (const Track& t : tracks_) f.viable += t.has_key ? 1 : 0;

  refill(gray, f);
  // A fit that failed on enough pairs found the keyframe's points inconsistent: start anew. One
  // that failed for lack of depth keeps the keyframe, so the next frame with depth recovers the
  // motion made meanwhile.
  const bool inconsistent = f.failed && int(current.size()) >= params_.rigid.min_inliers;
  if (inconsistent || f.viable < params_.keyframe_min_tracks) {
    make_keyframe(depth, k);
    f.new_keyframe = true;
  }
  previous_ = std::move(pyramid);
  f.odom_from_camera = pose_;
  f.covariance = covariance_;
  f.tracks = int(tracks_.size());
  return f;
}

}  // namespace plexus::trackers
