// modal_walker.cpp — one modal directive at a time, open loop with an execution error
// (modal_walker.hpp).
#include "modal_walker.hpp"

#include <cmath>
#include <string>

#include "depth_camera.hpp"
#include "hubo_ingress.hpp"
#include "plexus/error.hpp"

namespace plexus::sources {

ModalWalker::ModalWalker(const ModalWalkerConfig& config, std::uint64_t seed)
    : config_(config), seed_(seed) {}

bool ModalWalker::command(const ModalCommand& cmd) {
  if (!std::isfinite(cmd.amount) || cmd.amount < 0.0)
    throw Error(std::string("hubo_ingress: a ") + modal_kind_name(cmd.kind) +
                " directive needs a finite amount >= 0, got " + std::to_string(cmd.amount));
  if (cmd.kind == ModalKind::stop) {
    remaining_ = 0.0;
    return true;
  }
  if (busy()) {
    ++ignored_;
    return false;
  }
  if (cmd.amount == 0.0) return true;
  // Counter-based draws: the same directives give the same walk.
  const std::uint64_t key = splitmix64(seed_ * 0x9E3779B97F4A7C15ULL ^
                                       static_cast<std::uint64_t>(directives_ + 1));
  const double scale = std::max(0.5, 1.0 + config_.scale_error * standard_normal(key));
  const double drift = config_.yaw_drift * standard_normal(splitmix64(key + 1));
  double speed = 0.0;
  velocity_.setZero();
  switch (cmd.kind) {
    case ModalKind::turn_left: velocity_.z() = speed = config_.turn_speed; break;
    case ModalKind::turn_right: velocity_.z() = -(speed = config_.turn_speed); break;
    case ModalKind::step_forward: velocity_.x() = speed = config_.walk_speed; break;
    case ModalKind::step_backward: velocity_.x() = -(speed = config_.walk_speed); break;
    case ModalKind::sidestep_left: velocity_.y() = speed = config_.sidestep_speed; break;
    case ModalKind::sidestep_right: velocity_.y() = -(speed = config_.sidestep_speed); break;
    case ModalKind::stop: break;
  }
  if (speed <= 0.0) return true;
  // Walking and sidestepping slip in heading (rad per metre); a turn's error is its scale.
  if (cmd.kind != ModalKind::turn_left && cmd.kind != ModalKind::turn_right)
    velocity_.z() = drift * speed;
  remaining_ = cmd.amount * scale / speed;
  ++directives_;
  return true;
}

void ModalWalker::advance(HuboIngress& scene, double dt) {
  const double moving = std::min(dt, remaining_);
  if (moving > 0.0) scene.advance(moving, velocity_.x(), velocity_.y(), velocity_.z());
  remaining_ -= moving;
  if (remaining_ < 1e-12) remaining_ = 0.0;
  if (dt - moving > 0.0) scene.advance(dt - moving, 0.0, 0.0, 0.0);
}

}  // namespace plexus::sources
