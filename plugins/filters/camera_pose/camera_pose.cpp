// plugins/filters/camera_pose/camera_pose.cpp — the camera's pose in the world from the robot
// base's (an EKF's estimate) and how the camera is mounted on the base.
//
//   ekf:    { use: pose_ekf, ... }                     # world from base
//   camera: { use: camera_pose, inputs: { pose: ekf.pose },
//             params: { position: [0.05, 0, 1.2], roll_pitch_yaw: [0, 20, 0] } }
//   world:  { use: to_world, inputs: { cloud: sim.cloud, pose: camera.pose } }
#include <string>

#include "plexus/camera_mount.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::filters {
namespace {

class CameraPose final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("camera_pose", plexus::StageKind::filter)
        .doc("World from the camera's optical frame = world from the base (the input) × the "
             "camera's mount on the base: its position and its body's roll, pitch (positive "
             "looks down) and yaw, in degrees, the body x forward, y left, z up; the optical "
             "frame x right, y down, z forward. The covariance is the base's, unchanged (the "
             "mount is known exactly).")
        .input<plexus::Pose>("pose", "the base's pose in the world")
        .output<plexus::Pose>("pose", "the camera's: sensor_frame_id = `sensor_frame`")
        .param(ParamSpec::numbers("position", {0.0, 0.0, 1.2}).size(3).unit("m")
                   .doc("the camera on the base (x forward, y left, z up); the G1's D435i is "
                        "about 1.2 m up"))
        .param(ParamSpec::numbers("roll_pitch_yaw", {0.0, 20.0, 0.0}).size(3).unit("deg")
                   .range(-360.0, 360.0)
                   .doc("the camera body's roll, pitch (positive looks down) and yaw on the base"))
        .param(ParamSpec::string("sensor_frame", "camera").doc("the output's child frame id"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    const auto& t = p.numbers("position");
    const auto& a = p.numbers("roll_pitch_yaw");
    base_from_camera_ = plexus::camera_mount({t[0], t[1], t[2]}, {a[0], a[1], a[2]});
    sensor_frame_ = p.string("sensor_frame");
  }

  void process(plexus::StageContext& ctx) override {
    const auto base = ctx.input<plexus::Pose>("pose");
    plexus::require_valid(*base, ctx.stage_id() + ": input 'pose'");
    plexus::Pose camera = *base;
    camera.world_from_sensor = base->world_from_sensor * base_from_camera_;
    camera.sensor_frame_id = sensor_frame_;
    ctx.output("pose", std::move(camera));
  }

 private:
  Eigen::Isometry3d base_from_camera_ = Eigen::Isometry3d::Identity();
  std::string sensor_frame_ = "camera";
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("camera_pose");
  m.stage<CameraPose>();
  return m;
}

}  // namespace
}  // namespace plexus::filters

PLEXUS_PLUGIN(plexus::filters::manifest)
