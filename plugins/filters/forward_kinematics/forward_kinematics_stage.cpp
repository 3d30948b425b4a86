// forward_kinematics_stage.cpp — the forward_kinematics stage type and the plugin's manifest.
#include "forward_kinematics.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::filters {
namespace {

class ForwardKinematicsStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("forward_kinematics", plexus::StageKind::filter)
        .doc("The robot's skeleton in the camera frame from its joint state (seed 001, eqs. 2, "
             "3, 5): per chain, the standard-DH frames' origins X_0..X_n as a polyline (with "
             "the corner after each row's d inserted where a is non-zero too), mapped by T "
             "into the camera frame, and m interpolation points per link. T maps robot-base "
             "points INTO the camera frame (X_camera = T X_robot); it is given as "
             "camera_from_robot or fitted at configure time to calibration_pairs (rigid "
             "least squares, eq. 4 done for >= 3 non-collinear pairs), whose RMS residual is "
             "published as the summary `calibration_rms` (m). A joint missing from the state "
             "or a non-finite position is an error naming the joint.")
        .input<plexus::JointState>("joints", "joint positions (rad) by name, e.g. left_s0")
        .output<plexus::Skeleton>("skeleton",
                                  "per chain: vertices, movable links, end effector X_n and the "
                                  "x_k of eq. 5, in frame `frame`, stamped as the joint state")
            .has_from_param(plexus::property::frame, "frame")
        .param(ParamSpec::yaml("chains")
                   .required()
                   .doc("list of chains {name, base, rows, joints, movable}: base = the "
                        "chain's frame 0 on the robot base ({xyz, rpy}, {matrix}, or a list "
                        "of those composed left to right); rows = list of {d, a, alpha, "
                        "theta_offset} (m, rad; named keys, standard DH: Rz(q + "
                        "theta_offset) Tz(d) Tx(a) Rx(alpha)); joints = one joint name per row "
                        "(\"\" or null: fixed); movable = false for a fixed chain such as "
                        "the torso (default true)"))
        .param(ParamSpec::yaml("camera_from_robot")
                   .doc("T of eq. 3, robot base -> camera: {xyz: [m], rpy: [rad]} (URDF "
                        "convention), {matrix: 4 rows of 4}, or a list of those composed left "
                        "to right; exactly one of this and calibration_pairs"))
        .param(ParamSpec::yaml("calibration_pairs")
                   .doc("list of {robot: [x, y, z], camera: [x, y, z]} (m), the same points "
                        "in both frames: >= 3 pairs, not collinear; T is their rigid "
                        "least-squares fit"))
        .param(ParamSpec::real("calibration_max_rms", 0.02)
                   .unit("m")
                   .range(0.0, 1.0)
                   .doc("a calibration fit leaving a larger RMS residual is refused (pairs out "
                        "of order, or not in metres)"))
        .param(ParamSpec::integer("points_per_link", 5)
                   .range(1, 1000)
                   .doc("m of eq. 5: interpolation points per link"))
        .param(ParamSpec::string("frame", "camera").doc("frame_id of the skeleton"))
        .check(plexus::check_by_throwing(
            [](const plexus::Params& p) { read_forward_kinematics_config(p); }))
        .build();
  }

  void configure(const plexus::Params& params) override {
    fk_.emplace(read_forward_kinematics_config(params));
  }

  void process(plexus::StageContext& ctx) override {
    const auto joints = ctx.input<plexus::JointState>("joints");
    auto skeleton = std::make_shared<plexus::Skeleton>();
    fk_->compute(*joints, *skeleton);
    if (fk_->config().calibration_rms && !rms_published_) {
      ctx.results().set("calibration_rms", *fk_->config().calibration_rms);
      rms_published_ = true;
    }
    ctx.output("skeleton", std::shared_ptr<const plexus::Skeleton>(std::move(skeleton)));
  }

 private:
  std::optional<ForwardKinematics> fk_;
  bool rms_published_ = false;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("forward_kinematics");
  m.stage<ForwardKinematicsStage>();
  return m;
}

}  // namespace
}  // namespace plexus::filters

PLEXUS_PLUGIN(plexus::filters::manifest)
