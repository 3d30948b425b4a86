// visual_odometry.cpp — the keyframe visual odometry of seed 002, IV and its RANSAC rigid fit.
//
//   plexus::trackers::VisualOdometry vo(params);
//   for (each frame) pose = vo.process(gray, depth_in_metres(depth), depth.intrinsics).odom_from_camera;
#include "visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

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
  for (const cv::Point2f& c : corners) tracks_.push_back(Track{c, false, Eigen::Vector3d::Zero()});
  f.detected = int(corners.size());
}

void VisualOdometry::make_keyframe(const cv::Mat& depth, const PinholeIntrinsics& k) {
  key_pose_ = pose_;
  key_covariance_ = covariance_;
  for (Track& t : tracks_) t.has_key = back_project(depth, k, t.px, t.key_point);
  ++keyframes_;
}

VoFrame VisualOdometry::process(const cv::Mat& gray, const cv::Mat& depth,
                                const PinholeIntrinsics& k) {
  if (gray.type() != CV_8UC1 || depth.type() != CV_32FC1 || gray.size() != depth.size())
    throw Error("visual odometry needs a CV_8UC1 image and a CV_32FC1 depth of the same size");
  VoFrame f;
  ++frame_;
  if (previous_.empty()) {
    refill(gray, f);
    make_keyframe(depth, k);
    previous_ = gray.clone();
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
    const cv::Size win(params_.window, params_.window);
    const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::calcOpticalFlowPyrLK(previous_, gray, p0, p1, forward_ok, error, win,
                             params_.pyramid_levels, stop);
    cv::calcOpticalFlowPyrLK(gray, previous_, p1, back, backward_ok, error, win,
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
    pose_ = key_pose_ * fit.to_from_from;
    const Eigen::Matrix<double, 6, 6> A = adjoint(key_pose_);
    covariance_ = key_covariance_ + A * fit.covariance * A.transpose();
    std::vector<bool> inlier(current.size(), false);
    for (int i : fit.inliers) inlier[i] = true;
    for (std::size_t j = 0; j < which.size(); ++j)
      if (!inlier[j]) tracks_[which[j]].has_key = false;
    f.inliers = int(fit.inliers.size());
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
  previous_ = gray.clone();
  f.odom_from_camera = pose_;
  f.covariance = covariance_;
  f.tracks = int(tracks_.size());
  return f;
}

}  // namespace plexus::trackers
