// plugins/filters/planar_pose/planar_pose.cpp — a pose's planar part: x, y and yaw, at z = 0
// and level. A rectified cloud (ground_tracker: the head levelled on the ground under it) is
// placed in the world by the head's planar pose; the tilt and height come from the ground.
//
//   vo:     { use: visual_odometry, inputs: { color: cam.color_1, depth: cam.depth_1 } }
//   ground: { use: planar_pose, inputs: { pose: vo.pose }, params: { sensor_frame: ground } }
//   world:  { use: to_world, inputs: { cloud: tracker.obstacles, pose: ground.pose } }
#include <cmath>
#include <string>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::filters {
namespace {

class PlanarPoseStage final : public Stage {
 public:
  static StageContract contract() {
    return ContractBuilder("planar_pose", StageKind::filter)
        .doc("The input pose's planar part: its position's x, y at z = 0 and its heading "
             "(the yaw of its x axis projected on the ground), roll and pitch 0. The "
             "covariance keeps the x, y, yaw rows and columns, the others 0. Frame kept; "
             "sensor_frame_id `sensor_frame` (empty: the input's).")
        .input<Pose>("pose", "any pose whose parent frame is z up")
        .output<Pose>("pose", "x, y, yaw of the input, level at z = 0")
            .has_like(property::frame, "pose")
        .param(ParamSpec::string("sensor_frame", "")
                   .doc("the output's child frame id (e.g. ground_tracker's ground_frame, so "
                        "to_world places the rectified cloud with it); empty keeps the input's"))
        .build();
  }

  void configure(const Params& p) override { sensor_frame_ = p.string("sensor_frame"); }

  void process(StageContext& ctx) override {
    const auto in = ctx.input<Pose>("pose");
    require_valid(*in, ctx.stage_id() + ": input 'pose'");
    const Eigen::Isometry3d& t = in->world_from_sensor;
    const Eigen::Vector3d x = t.linear().col(0);
    if (std::hypot(x.x(), x.y()) < 1e-6)
      throw Error(ctx.stage_id() + ": the pose's x axis points straight up or down, it has no "
                                   "heading on the ground");
    Pose out = *in;
    out.world_from_sensor = Eigen::Translation3d(t.translation().x(), t.translation().y(), 0.0) *
                            Eigen::AngleAxisd(std::atan2(x.y(), x.x()), Eigen::Vector3d::UnitZ());
    for (int i : {2, 3, 4}) {
      out.covariance.row(i).setZero();
      out.covariance.col(i).setZero();
    }
    if (!sensor_frame_.empty()) out.sensor_frame_id = sensor_frame_;
    ctx.output("pose", std::move(out));
  }

 private:
  std::string sensor_frame_;
};

PluginManifest manifest() {
  PluginManifest m("planar_pose");
  m.stage<PlanarPoseStage>();
  return m;
}

}  // namespace
}  // namespace plexus::filters

PLEXUS_PLUGIN(plexus::filters::manifest)
