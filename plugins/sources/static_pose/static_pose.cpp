// plugins/sources/static_pose/static_pose.cpp — a fixed camera pose, every frame.
//
// For sensors without odometry or kinematics (a tripod, a recording without poses): the
// camera's position in the world and its roll, pitch and yaw (the camera body: x forward,
// y left, z up; pitch positive down), turned into world_from_sensor for the optical frame
// (x right, y down, z forward) that depth images and clouds use.
//
//   camera_pose:
//     use: static_pose
//     params: { position: [0, 0, 1.0], roll_pitch_yaw: [0, 20, 0] }   # 1 m up, 20 deg down
#include <cmath>

#include <Eigen/Geometry>

#include "plexus/camera_mount.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sources {
namespace {

class StaticPose final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("static_pose", plexus::StageKind::source)
        .doc("A fixed world-from-camera pose on every frame, for sensors without odometry. "
             "Never ends its stream: another source decides the run's length.")
        .output<plexus::Pose>("pose", "world from the camera's optical frame")
            .has(plexus::property::frame, plexus::kWorldFrame)
            .has_from_param(plexus::property::sensor_frame, "sensor_frame")
        .param(ParamSpec::numbers("position", {0, 0, 0}).size(3).unit("m")
                   .doc("the camera in the world (x forward, y left, z up)"))
        .param(ParamSpec::numbers("roll_pitch_yaw", {0, 0, 0}).size(3).unit("deg")
                   .range(-360, 360)
                   .doc("the camera body's roll, pitch (positive looks down) and yaw"))
        .param(ParamSpec::string("sensor_frame", "camera").doc("the pose's child frame id"))
        .param(ParamSpec::real("rate_hz", 30.0).unit("Hz").at_least(1e-3)
                   .doc("stamps are frame / rate_hz"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    const auto& t = p.numbers("position");
    const auto& a = p.numbers("roll_pitch_yaw");
    pose_.world_from_sensor = plexus::camera_mount({t[0], t[1], t[2]}, {a[0], a[1], a[2]});
    pose_.sensor_frame_id = p.string("sensor_frame");
    period_ = 1.0 / p.real("rate_hz");
  }

  void process(plexus::StageContext& ctx) override {
    plexus::Pose pose = pose_;
    pose.stamp = double(ctx.frame()) * period_;
    ctx.set_stamp(pose.stamp);
    ctx.output("pose", std::move(pose));
  }

 private:
  plexus::Pose pose_;
  double period_ = 1.0 / 30;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("static_pose");
  m.stage<StaticPose>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
