// modal_walker.hpp — Hubo 2+'s walking controller as the hubo_ingress scene executes it: one
// modal directive at a time (seed 002 §IV: "modal directives such as 'walk forward', 'stop',
// 'turn in place left' ... the robot cannot turn while walking"; §V: steps backward and
// sidesteps, "these moves cannot be combined"), run open loop with an execution error, so
// that where the robot ends up is known only through its perception (visual odometry).
//
//   ModalWalker walker(ModalWalkerConfig{}, /*seed=*/1);
//   walker.command({plexus::ModalKind::step_forward, 1.2});  // walk 1.2 m (about)
//   walker.advance(scene, 1.0 / 30);                          // 1/30 s of it
//   if (!walker.busy()) ...                                   // done: the next one may start
//
// A directive of size a lasts a·(1 + e)/speed, e ~ N(0, scale_error) drawn per directive (the
// robot's steps are not exactly the commanded length), and a walk turns the heading by
// N(0, yaw_drift) radians per metre (a walking robot's slip). A new directive while one runs
// is ignored (counted), except stop, which ends the running one at once.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "plexus/types/modal_command.hpp"

namespace plexus::sources {

class HuboIngress;

struct ModalWalkerConfig {
  double walk_speed = 0.5;       // m/s forward and backward (seed 002 §II: normal 0.5)
  double sidestep_speed = 0.15;  // m/s sideways
  double turn_speed = 0.5;       // rad/s in place
  double scale_error = 0.03;     // sigma of the executed size's relative error per directive
  double yaw_drift = 0.02;       // rad per metre walked, sigma, drawn per directive
};

class ModalWalker {
 public:
  ModalWalker(const ModalWalkerConfig& config, std::uint64_t seed);

  // Starts `cmd`; false (ignored) when another directive still runs. stop ends it and is
  // always taken. Throws plexus::Error on a negative or non-finite amount.
  bool command(const ModalCommand& cmd);
  // Walks the scene `dt` seconds: the running directive for as long as it lasts, then stands.
  void advance(HuboIngress& scene, double dt);

  bool busy() const { return remaining_ > 0.0; }
  std::int64_t directives() const { return directives_; }  // directives started
  std::int64_t ignored() const { return ignored_; }        // arrived while busy

  // The body velocity (vx, vy, w) of the running directive; zero when idle.
  Eigen::Vector3d velocity() const { return busy() ? velocity_ : Eigen::Vector3d::Zero(); }

 private:
  ModalWalkerConfig config_;
  std::uint64_t seed_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  double remaining_ = 0.0;  // s of the running directive
  std::int64_t directives_ = 0;
  std::int64_t ignored_ = 0;
};

}  // namespace plexus::sources
