// DH chains as polylines and the rigid least-squares fit (plexus/kinematics.hpp).
#include "plexus/kinematics.hpp"

#include <cmath>
#include <string>

#include <Eigen/SVD>

#include "plexus/error.hpp"

namespace plexus {
namespace {

void add_vertex(ChainPolyline& line, const Eigen::Vector3d& p, bool movable) {
  if (!line.vertices.empty() && (p - line.vertices.back()).norm() < 1e-9) return;
  if (!line.vertices.empty()) line.link_movable.push_back(movable ? 1 : 0);
  line.vertices.push_back(p);
}

std::string point_text(const Eigen::Vector3d& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
         std::to_string(p.z()) + ")";
}

// A point set spans at least a line's worth of directions when its second-largest singular
// value is not negligible against the largest: otherwise the rotation about that line is free.
void require_not_collinear(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& mean,
                           const char* which) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(scatter).singularValues();
  if (s(0) < 1e-12)
    throw Error(std::string("the ") + which + " points all coincide at " + point_text(mean) +
                ": a rigid transform needs at least 3 points that are not on one line");
  if (s(1) < 1e-9 * s(0))
    throw Error(std::string("the ") + which + " points are collinear: the rotation about "
                "their line is undetermined; give at least 3 points that are not on one line");
}

}  // namespace

Eigen::Isometry3d dh_transform(const DhRow& row, double theta) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.rotate(Eigen::AngleAxisd(theta + row.theta_offset, Eigen::Vector3d::UnitZ()));
  a.translate(Eigen::Vector3d(row.a, 0.0, row.d));  // Tz(d) · Tx(a) commute
  a.rotate(Eigen::AngleAxisd(row.alpha, Eigen::Vector3d::UnitX()));
  return a;
}

ChainPolyline dh_polyline(const DhChain& chain, const std::vector<double>& angles) {
  if (angles.size() != chain.rows.size())
    throw Error("chain '" + chain.name + "' has " + std::to_string(chain.rows.size()) +
                " DH rows but " + std::to_string(angles.size()) + " joint angles were given");
  ChainPolyline line;
  Eigen::Isometry3d frame = chain.base_from_chain;
  add_vertex(line, frame.translation(), false);
  bool turned = false;
  for (std::size_t i = 0; i < chain.rows.size(); ++i) {
    if (!std::isfinite(angles[i]))
      throw Error("chain '" + chain.name + "': the angle of row " + std::to_string(i) +
                  (i < chain.joints.size() && !chain.joints[i].empty()
                       ? " (joint '" + chain.joints[i] + "')"
                       : std::string()) +
                  " is not finite");
    turned = turned || (i < chain.joints.size() && !chain.joints[i].empty());
    const DhRow& row = chain.rows[i];
    // Rz(θ) Tz(d): the corner before the `a` offset.
    Eigen::Isometry3d corner = frame;
    corner.rotate(Eigen::AngleAxisd(angles[i] + row.theta_offset, Eigen::Vector3d::UnitZ()));
    corner.translate(Eigen::Vector3d(0.0, 0.0, row.d));
    if (row.d != 0.0 && row.a != 0.0) add_vertex(line, corner.translation(), turned);
    corner.translate(Eigen::Vector3d(row.a, 0.0, 0.0));
    corner.rotate(Eigen::AngleAxisd(row.alpha, Eigen::Vector3d::UnitX()));
    frame = corner;
    add_vertex(line, frame.translation(), turned);
  }
  line.base_from_end = frame;
  return line;
}

RigidFit fit_rigid_transform(const std::vector<Eigen::Vector3d>& from,
                             const std::vector<Eigen::Vector3d>& to) {
  if (from.size() != to.size())
    throw Error("a rigid fit needs point pairs: " + std::to_string(from.size()) +
                " points against " + std::to_string(to.size()));
  if (from.size() < 3)
    throw Error("a rigid fit needs at least 3 point pairs, got " + std::to_string(from.size()));
  Eigen::Vector3d mean_from = Eigen::Vector3d::Zero(), mean_to = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (!from[i].allFinite() || !to[i].allFinite())
      throw Error("point pair " + std::to_string(i + 1) + " holds a NaN or infinite coordinate");
    mean_from += from[i];
    mean_to += to[i];
  }
  mean_from /= static_cast<double>(from.size());
  mean_to /= static_cast<double>(to.size());
  require_not_collinear(from, mean_from, "first");
  require_not_collinear(to, mean_to, "second");

  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i)
    cross += (to[i] - mean_to) * (from[i] - mean_from).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;  // no mirror
  RigidFit fit;
  fit.to_from_from.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  fit.to_from_from.translation() = mean_to - fit.to_from_from.linear() * mean_from;
  double sum = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i)
    sum += (fit.to_from_from * from[i] - to[i]).squaredNorm();
  fit.rms = std::sqrt(sum / static_cast<double>(from.size()));
  return fit;
}

}  // namespace plexus
