// Checks shared by the stages that consume the framework's port types.
#include <cmath>

#include "plexus/error.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/modal_command.hpp"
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

namespace {
constexpr ModalKind kModalKinds[] = {ModalKind::stop,          ModalKind::turn_left,
                                     ModalKind::turn_right,    ModalKind::step_forward,
                                     ModalKind::step_backward, ModalKind::sidestep_left,
                                     ModalKind::sidestep_right};
}  // namespace

const char* modal_kind_name(ModalKind kind) {
  switch (kind) {
    case ModalKind::stop: return "stop";
    case ModalKind::turn_left: return "turn_left";
    case ModalKind::turn_right: return "turn_right";
    case ModalKind::step_forward: return "step_forward";
    case ModalKind::step_backward: return "step_backward";
    case ModalKind::sidestep_left: return "sidestep_left";
    case ModalKind::sidestep_right: return "sidestep_right";
  }
  return "stop";
}

std::optional<ModalKind> modal_kind_from_name(const std::string& name) {
  for (ModalKind k : kModalKinds)
    if (name == modal_kind_name(k)) return k;
  return std::nullopt;
}

const char* to_string(ObstacleState state) {
  return state == ObstacleState::real ? "real" : "phantom";
}

}  // namespace plexus
