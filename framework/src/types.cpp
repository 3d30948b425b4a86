// Checks shared by the stages that consume the framework's port types.
#include <cmath>

#include "plexus/error.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"

namespace plexus {

void require_frame(const Cloud& cloud, const std::string& expected, const std::string& who) {
  if (cloud.frame_id != expected)
    throw Error(who + " needs a cloud in frame '" + expected + "' but got one in frame '" +
                (cloud.frame_id.empty() ? std::string("<none>") : cloud.frame_id) +
                "' (connect it through a to_world stage?)");
}

void require_valid(const Pose& pose, const std::string& who, double tolerance) {
  const auto& m = pose.world_from_sensor.matrix();
  if (!m.allFinite()) throw Error(who + ": the pose holds NaN or infinite values");
  const Eigen::Matrix3d r = pose.world_from_sensor.linear();
  const double err = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > tolerance || r.determinant() < 0)
    throw Error(who + ": the pose's rotation is not orthonormal (error " + std::to_string(err) +
                ")");
}

const char* to_string(ObstacleState state) {
  return state == ObstacleState::real ? "real" : "phantom";
}

}  // namespace plexus
