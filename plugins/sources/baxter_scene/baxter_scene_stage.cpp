// baxter_scene_stage.cpp — the `baxter_scene` source stage: seed 001's eye-to-hand Kinect
// watching a dual-arm Baxter (baxter_scene.hpp), with the joint states, per-point ground truth
// and the true nearest obstacle of each arm.
#include <memory>
#include <string>

#include "baxter_scene.hpp"
#include "depth_camera_params.hpp"
#include "plexus/error.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/stage.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sources {
namespace {

constexpr const char* kCameraFrame = "camera";

BaxterSceneConfig config_of(const Params& p) {
  BaxterSceneConfig config;
  config.camera_from_robot = pose_from_xyz_rpy(p.numbers("camera_from_robot"));
  config.period = p.real("period");
  config.rate_hz = p.real("rate_hz");
  config.hand_clearance = p.real("hand_clearance");
  config.clothing = p.real("clothing");
  config.d_obs = p.real("d_obs");
  return config;
}

class BaxterSceneSource final : public Stage {
 public:
  static StageContract contract() {
    ContractBuilder builder("baxter_scene", StageKind::source);
    builder
        .doc("Seed 001's embedded scene: an eye-to-hand Kinect (VGA, f = 525) watching a "
             "dual-arm Baxter ray-cast per frame. The arms follow Baxter's DH chains "
             "(plexus::dh_polyline, the forward_kinematics stage's kinematics) as capsules "
             "whose radii vary along the arm, with bulky elbow and wrist spheres 3.5 cm beyond "
             "the links; torso, head and pedestal; a table with clutter 0.3-0.6 m from the "
             "arms; a box held in the right gripper (the operated object); a human hand and "
             "forearm sweeping past the left arm at hand_clearance. Both arms move "
             "(sinusoids of 0.15-0.4 rad around a working pose in front of the torso). "
             "Kinect-like noise (sigma = k z^2), 1 mm depth steps and dropouts, deterministic "
             "for a seed.")
        .output<Cloud>("cloud", "organized width x height, frame 'camera' (optical: x right, "
                                "y down, z forward), NaN where there is no return")
            .has(plexus::property::organized, "yes")
            .has(plexus::property::frame, kCameraFrame)
        .output<JointState>("joints", "the true angles of left_s0 .. left_w2, right_s0 .. "
                                      "right_w2 (rad) at the frame's stamp")
        .output<Labels>("truth_labels",
                        "per point of `cloud`, by object (robot_category values): 1 robot "
                        "(arms, gripper, torso, head, pedestal), 5 operated (the held box), "
                        "6 other (hand, table, clutter, floor), 0 no return; which points are "
                        "an arm's obstacles is for the evaluation to decide")
        .output<CollisionPoints>("truth",
                                 "per arm (left, right): the true nearest pair between the "
                                 "arm's movable shapes and the obstacles (hand, table, "
                                 "clutter, floor), from the primitives: distance = clearance, "
                                 "p_cr on the arm, p_co (= p_co_filtered) on the obstacle, "
                                 "camera frame; nearest empty beyond d_obs; sphere 0, "
                                 "velocity 0")
            .has(plexus::property::frame, kCameraFrame)
        .param(ParamSpec::integer("frames", 300).at_least(0)
                   .doc("frames before the stream ends; 0 = endless (the scene repeats every "
                        "`period`)"))
        .param(ParamSpec::real("rate_hz", 30.0).unit("Hz").at_least(1e-3)
                   .doc("frame rate: frame f is stamped f / rate_hz (the source does not sleep)"))
        .param(ParamSpec::integer("seed", 0).at_least(0)
                   .doc("noise seed: the same seed gives byte-identical frames"))
        .param(ParamSpec::real("period", 10.0).unit("s").range(0.1, 3600.0)
                   .doc("the joints and the hand repeat with this period; the hand passes the "
                        "left arm at t = period/4 and 3 period/4"))
        .param(ParamSpec::numbers("camera_from_robot", default_camera_from_robot()).size(6)
                   .doc("T of seed 001's eq. 3, mapping robot (Baxter base) points into the "
                        "camera's optical frame: [x, y, z] m, [roll, pitch, yaw] rad, R = "
                        "Rz(yaw) Ry(pitch) Rx(roll); the default puts the camera 2.2 m in "
                        "front of the base and 1.2 m above it, looking back 38.4 deg down"))
        .param(ParamSpec::real("hand_clearance", 0.08).unit("m").range(0.0, 0.3)
                   .doc("the closest the hand comes to the left arm's surface over a period "
                        "(calibrated at configure time on the frames of one period)"))
        .param(ParamSpec::real("clothing", 0.0).unit("m").range(0.0, 0.1)
                   .doc("added to the left forearm's radius (seed 001, Fig. 13); 0 = none"))
        .param(ParamSpec::real("d_obs", 0.3).unit("m").at_least(0.0)
                   .doc("truth reports no obstacle for an arm whose clearance exceeds this "
                        "(seed 001, eq. 12: 300 mm)"))
        .param(ParamSpec::real("dropout", 0.01).range(0.0, 0.5)
                   .doc("probability that a pixel with a hit returns nothing"));
    return add_depth_camera_params(builder)
        .check(plexus::check_by_throwing(&camera_of))
        .build();
  }

  void configure(const Params& p) override {
    const PinholeCamera camera = camera_of(p);
    depth_ = depth_model_of(p);
    frames_ = p.integer("frames");
    rate_hz_ = p.real("rate_hz");
    const BaxterSceneConfig config = config_of(p);
    if (!config.camera_from_robot.matrix().allFinite())
      throw ParamError("camera_from_robot", "camera_from_robot has a non-finite number");
    try {
      scene_ = std::make_unique<BaxterScene>(config);
    } catch (const ParamError&) {
      throw;
    } catch (const Error& e) {
      throw ParamError("hand_clearance", e.what());
    }
    renderer_ = std::make_unique<BaxterRenderer>(camera);
  }

  void process(StageContext& ctx) override {
    const std::int64_t frame = ctx.frame();
    if (frames_ > 0 && frame >= frames_) {
      ctx.end_of_stream();
      return;
    }
    const double t = static_cast<double>(frame) / rate_hz_;
    ctx.set_stamp(t);

    auto joints = std::make_shared<JointState>(scene_->joints_at(t));
    scene_->primitives_at(t, *joints, shapes_);

    auto cloud = std::make_shared<Cloud>();
    auto labels = std::make_shared<Labels>();
    renderer_->render(shapes_, scene_->config(), depth_, static_cast<std::uint64_t>(frame),
                      cloud->points, labels->values);
    cloud->frame_id = kCameraFrame;
    cloud->stamp = t;
    labels->frame_id = kCameraFrame;
    labels->stamp = t;
    auto truth = std::make_shared<CollisionPoints>(scene_->truth(shapes_, t));

    ctx.output<Cloud>("cloud", std::move(cloud));
    ctx.output<JointState>("joints", std::move(joints));
    ctx.output<Labels>("truth_labels", std::move(labels));
    ctx.output<CollisionPoints>("truth", std::move(truth));
  }

 private:
  std::unique_ptr<BaxterScene> scene_;
  std::unique_ptr<BaxterRenderer> renderer_;
  std::vector<ScenePrimitive> shapes_;
  DepthModel depth_;
  std::int64_t frames_ = 0;
  double rate_hz_ = 30.0;
};

PluginManifest manifest() {
  PluginManifest m("baxter_scene");
  m.stage<BaxterSceneSource>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
