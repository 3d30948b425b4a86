// visual_odometry_stage.cpp — the visual_odometry and no_movement tracker stages (seed 002, IV
// and V) and the plugin's manifest.
//
//   vo:    { use: visual_odometry, inputs: { color: cam.color, depth: cam.depth } }
//   still: { use: no_movement, inputs: { pose: vo.pose }, params: { frames: 10 } }
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "no_movement.hpp"
#include "plexus/camera_mount.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/rgbd.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/pose.hpp"
#include "visual_odometry.hpp"

namespace plexus::trackers {
namespace {

// The configuration: the odometry's parameters and where the camera sits on the body.
struct VoConfig {
  VisualOdometryParams vo;
  bool mounted = false;
  Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();
  std::string sensor_frame = "camera";
  std::string odom_frame = "odom";
};

// Moves the class's covariance, over a left perturbation exp(δ) of the pose in odom axes about
// odom's origin, to Pose's (x, y, z, and the rotation vector in odom axes about the pose's own
// position): p' = R(δω) p + δt ≈ p + δt − [p]× δω, so J = [I, −[p]×; 0, I] at the output pose.
Eigen::Matrix<double, 6, 6> pose_covariance(const Eigen::Matrix<double, 6, 6>& left,
                                            const Eigen::Vector3d& position) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::Vector3d& p = position;
  J.topRightCorner<3, 3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
  return J * left * J.transpose();
}

VoConfig read_vo_params(const plexus::Params& p) {
  VoConfig config;
  VisualOdometryParams& v = config.vo;
  v.max_features = int(p.integer("max_features"));
  v.quality_level = p.real("quality_level");
  v.min_distance = p.real("min_distance");
  v.refill_below = int(p.integer("refill_below"));
  v.window = int(p.integer("window"));
  v.pyramid_levels = int(p.integer("pyramid_levels"));
  v.fb_threshold = p.real("fb_threshold");
  v.f_threshold = p.real("f_threshold");
  v.keyframe_min_tracks = int(p.integer("keyframe_min_tracks"));
  v.min_depth = p.real("min_depth");
  v.max_depth = p.real("max_depth");
  v.rigid.iterations = int(p.integer("ransac_iterations"));
  v.rigid.inlier_threshold = p.real("inlier_threshold");
  v.rigid.min_inliers = int(p.integer("min_inliers"));
  v.rigid.seed = std::uint64_t(p.integer("seed"));
  v.depth_edge = p.real("depth_edge");
  v.refine_iterations = int(p.integer("refine_iterations"));
  v.chi2 = p.real("inlier_chi2");
  v.noise.depth_noise = p.real("depth_noise");
  v.noise.pixel_noise = p.real("pixel_noise");
  v.dense.levels = int(p.integer("dense_levels"));
  v.dense.iterations = int(p.integer("dense_iterations"));
  v.dense.max_points = int(p.integer("dense_points"));
  v.dense.depth_weight = p.real("dense_depth_weight");
  v.dense.prior_weight = p.real("dense_prior_weight");
  v.dense.min_depth = v.min_depth;
  v.dense.max_depth = v.max_depth;
  if (v.refill_below > v.max_features)
    throw plexus::ParamError("refill_below", "must not exceed max_features");
  if (v.keyframe_min_tracks > v.max_features)
    throw plexus::ParamError("keyframe_min_tracks", "must not exceed max_features");
  if (v.min_depth >= v.max_depth)
    throw plexus::ParamError("max_depth", "must be greater than min_depth");
  if (v.window % 2 == 0) throw plexus::ParamError("window", "must be odd");
  const auto& q = p.numbers("initial_pose");
  const Eigen::Quaterniond rotation(q[6], q[3], q[4], q[5]);
  if (!(rotation.norm() > 1e-9))
    throw plexus::ParamError("initial_pose", "the quaternion (qx, qy, qz, qw) is zero");
  const Eigen::Isometry3d initial(Eigen::Translation3d(q[0], q[1], q[2]) * rotation.normalized());
  if (p.has("mount")) {
    const auto& m = p.numbers("mount");
    for (double x : m)
      if (!std::isfinite(x))
        throw plexus::ParamError("mount", "holds a NaN or infinite value: give the camera's "
                                          "x y z (m) roll pitch yaw (deg) on the body");
    config.mounted = true;
    config.body_from_camera = plexus::camera_mount({m[0], m[1], m[2]}, {m[3], m[4], m[5]});
    config.sensor_frame = p.string("body_frame");
    if (config.sensor_frame.empty())
      throw plexus::ParamError("body_frame", "must name the body's frame");
  }
  config.odom_frame = p.string("frame");
  if (config.odom_frame.empty()) throw plexus::ParamError("frame", "must name the odometry frame");
  // initial_pose is the body's pose with a mount, so the camera starts at odom_from_body · mount
  v.initial = initial * config.body_from_camera;
  return config;
}

class VisualOdometryStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const VisualOdometryParams d;
    return plexus::ContractBuilder("visual_odometry", plexus::StageKind::tracker)
        .doc("RGB-D visual odometry against a keyframe (seed 002, IV): Good Features to Track, "
             "pyramidal Lucas-Kanade with a forward-backward check, outliers removed by a RANSAC "
             "fundamental-matrix fit, tracks kept as long as they last and refilled below "
             "`refill_below`; the features' 3-D points (depth back-projected with the "
             "intrinsics) are fitted rigidly to their keyframe's by RANSAC on 3 points "
             "(Kabsch), refit on the inliers, then refined by Gauss-Newton with each pair weighted "
             "by its depth noise (sigma_z = depth_noise · z² along the ray), then (dense_levels > 0) "
             "by a direct photometric and depth alignment of the frame to the keyframe on an "
             "image pyramid (Kerl et al. 2013, Student-t weights, the feature fit as a prior); "
             "a new keyframe when fewer than "
             "`keyframe_min_tracks` viable tracks remain. A frame whose fit fails keeps the last "
             "pose and counts a failure; a new keyframe follows unless the fit lacked depth "
             "(then the next frame with depth recovers the motion from the same keyframe). The covariance is the keyframe's "
             "plus the fit's sigma² (JᵀJ)⁻¹, sigma² from the inlier residuals.")
        .input<plexus::ColorImage>("color", "the colour image (CV_8UC3, BGR)")
        .input<plexus::DepthImage>("depth", "the depth registered to the colour image: same size "
                                            "and intrinsics")
        .output<plexus::Pose>("pose", "the camera's pose in the odometry frame `frame` (the "
                                      "start, or initial_pose), sensor frame \"camera\"; with "
                                      "`mount`, the body's (odom_from_camera · mount⁻¹), sensor "
                                      "frame `body_frame`; covariance over (x, y, z, and a "
                                      "small rotation vector in odom axes)")
            .has_from_param(property::frame, "frame")
        .param(ParamSpec::integer("max_features", d.max_features).range(10, 5000)
                   .doc("tracks kept at most"))
        .param(ParamSpec::real("quality_level", d.quality_level).range(1e-4, 1)
                   .doc("goodFeaturesToTrack's quality level (relative to the best corner)"))
        .param(ParamSpec::real("min_distance", d.min_distance).unit("px").range(1, 100)
                   .doc("smallest distance between features"))
        .param(ParamSpec::integer("refill_below", d.refill_below).range(0, 5000)
                   .doc("new features are detected when fewer tracks than this remain"))
        .param(ParamSpec::integer("window", d.window).unit("px").range(5, 101)
                   .doc("Lucas-Kanade window side (odd) at 640 px image width; scaled with the width "
                        "(11 px at 320) so that it covers the same field of view"))
        .param(ParamSpec::integer("pyramid_levels", d.pyramid_levels).range(0, 6)
                   .doc("Lucas-Kanade pyramid levels above the image"))
        .param(ParamSpec::real("fb_threshold", d.fb_threshold).unit("px").range(0.01, 20)
                   .doc("largest forward-backward tracking error kept"))
        .param(ParamSpec::real("f_threshold", d.f_threshold).unit("px").range(0.01, 20)
                   .doc("fundamental-matrix RANSAC: largest distance to the epipolar line"))
        .param(ParamSpec::integer("keyframe_min_tracks", d.keyframe_min_tracks).range(3, 5000)
                   .doc("a new keyframe when fewer viable tracks (with a 3-D point in the "
                        "keyframe, rigid inliers) remain"))
        .param(ParamSpec::real("min_depth", d.min_depth).unit("m").range(0, 100)
                   .doc("nearer depth counts as no return"))
        .param(ParamSpec::real("max_depth", d.max_depth).unit("m").range(0, 100)
                   .doc("farther depth counts as no return"))
        .param(ParamSpec::integer("ransac_iterations", d.rigid.iterations).range(1, 100000)
                   .doc("rigid RANSAC hypotheses (3 pairs each)"))
        .param(ParamSpec::real("inlier_threshold", d.rigid.inlier_threshold).unit("m")
                   .range(1e-4, 1).doc("rigid RANSAC: largest 3-D residual of an inlier"))
        .param(ParamSpec::integer("min_inliers", d.rigid.min_inliers).range(3, 5000)
                   .doc("fewer rigid inliers: the frame fails"))
        .param(ParamSpec::integer("seed", 1).range(0, 1000000000)
                   .doc("the rigid RANSAC sampler's seed (runs are deterministic)"))
        .param(ParamSpec::integer("failures_reported_after", 3).range(1, 1000)
                   .doc("this many failed frames in a row count one `failure_runs`"))
        .param(ParamSpec::real("depth_edge", d.depth_edge).range(1e-3, 10)
                   .doc("a feature's depth counts only when its 8 neighbours have a return within "
                        "depth_edge · z of it (depth discontinuities give the wrong point)"))
        .param(ParamSpec::integer("refine_iterations", d.refine_iterations).range(0, 100)
                   .doc("Gauss-Newton iterations refining the RANSAC fit with each pair weighted "
                        "by its depth noise (0: none)"))
        .param(ParamSpec::real("inlier_chi2", d.chi2).range(0.1, 1000)
                   .doc("refined inliers: largest Mahalanobis distance² of a pair (3 dof)"))
        .param(ParamSpec::real("depth_noise", d.noise.depth_noise).unit("1/m").range(1e-5, 1)
                   .doc("depth noise along the ray, sigma_z = depth_noise · z² (Kinect-like)"))
        .param(ParamSpec::real("pixel_noise", d.noise.pixel_noise).unit("px").range(1e-3, 100)
                   .doc("noise across the ray, z · pixel_noise / f"))
        .param(ParamSpec::integer("dense_levels", d.dense.levels).range(0, 6)
                   .doc("the dense refinement after the feature fit: direct photometric and "
                        "depth alignment of the frame to the keyframe (Kerl et al. 2013) over "
                        "this many pyramid levels, coarse to fine (0: none)"))
        .param(ParamSpec::integer("dense_iterations", d.dense.iterations).range(1, 100)
                   .doc("dense refinement: Gauss-Newton iterations per level at most"))
        .param(ParamSpec::integer("dense_points", d.dense.max_points).range(100, 1000000)
                   .doc("dense refinement: keyframe pixels with depth used per level at most "
                        "(a regular subsample)"))
        .param(ParamSpec::real("dense_depth_weight", d.dense.depth_weight).range(0, 1e6)
                   .doc("dense refinement: the depth residuals' weight against the photometric "
                        "ones, each normalised by its Student-t scale (0: photometric only)"))
        .param(ParamSpec::real("dense_prior_weight", d.dense.prior_weight).range(0, 1e6)
                   .doc("dense refinement: the feature fit as a prior, its information "
                        "(inverse covariance) times this (0: the dense residuals alone)"))
        .param(ParamSpec::numbers("initial_pose", {0, 0, 0, 0, 0, 0, 1}).size(7)
                   .doc("odom from camera at the first frame (odom from body with `mount`): "
                        "tx ty tz (m) qx qy qz qw, TUM's order"))
        .param(ParamSpec::numbers("mount").size(6).range(-360.0, 360.0)
                   .doc("the camera on the body: x y z (m) roll pitch yaw (deg), as "
                        "merge_clouds' mount_i (plexus::camera_mount); the output is then the "
                        "body's pose. Unset: the camera's"))
        .param(ParamSpec::string("frame", "odom")
                   .doc("the odometry frame's id: `world` when the odometry is the pipeline's "
                        "world (fixed to the ground at the robot's start, what to_world and "
                        "occupancy_grid take)"))
        .param(ParamSpec::string("body_frame", "base")
                   .doc("the output's sensor_frame_id with `mount`"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_vo_params(p); }))
        .build();
  }

  void configure(const plexus::Params& params) override {
    config_ = read_vo_params(params);
    vo_.emplace(config_.vo);
    report_after_ = int(params.integer("failures_reported_after"));
  }

  void process(plexus::StageContext& ctx) override {
    const auto color = ctx.input<plexus::ColorImage>("color");
    const auto depth = ctx.input<plexus::DepthImage>("depth");
    const std::string who = "visual_odometry '" + ctx.stage_id() + "'";
    plexus::require_registered(*color, *depth, who);
    const plexus::PinholeIntrinsics& k = color->intrinsics;
    cv::Mat gray;
    cv::cvtColor(color->image, gray, cv::COLOR_BGR2GRAY);
    cv::Mat metres;
    try {
      metres = plexus::depth_in_metres(*depth);
    } catch (const plexus::Error& e) {
      throw plexus::Error(who + ": " + e.what());
    }
    const VoFrame f = vo_->process(gray, metres, k);

    plexus::Results& r = ctx.results();
    r.record("tracks", f.tracks);
    r.record("viable", f.viable);
    r.record("inliers", f.inliers);
    if (f.inliers > 0) r.record("rms", f.rms);
    r.count("keyframes", f.new_keyframe ? 1 : 0);
    r.count("failures", f.failed ? 1 : 0);
    if (config_.vo.dense.levels > 0) r.count("dense_refined", f.dense ? 1 : 0);
    run_ = f.failed ? run_ + 1 : 0;
    if (run_ == report_after_) r.count("failure_runs");
    if (run_ > longest_run_) {
      longest_run_ = run_;
      r.set("longest_failure_run", double(longest_run_));
    }

    plexus::Pose pose;
    pose.world_from_sensor = f.odom_from_camera * config_.body_from_camera.inverse();
    pose.covariance = pose_covariance(f.covariance, pose.world_from_sensor.translation());
    pose.frame_id = config_.odom_frame;
    pose.sensor_frame_id = config_.sensor_frame;
    pose.stamp = color->stamp;
    ctx.output("pose", std::move(pose));
  }

 private:
  VoConfig config_;
  std::optional<VisualOdometry> vo_;
  int report_after_ = 3;
  int run_ = 0;
  int longest_run_ = 0;
};

class NoMovementStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("no_movement", plexus::StageKind::tracker)
        .doc("Reports \"no movement\" (seed 002, V: docking takes its final measurement only "
             "when visual odometry reports no movement) when the last `frames` poses all lie "
             "within `translation` and `rotation` of the newest. A tracker: it keeps a window "
             "of poses and emits its decision on every tick for a planner or a sink.")
        .input<plexus::Pose>("pose", "a pose stream, e.g. visual_odometry's")
        .output<NoMovement>("no_movement", "the decision, how long it has held, and the "
                                           "window's largest translation and rotation")
        .param(ParamSpec::integer("frames", 10).range(2, 100000)
                   .doc("N: the poses the decision looks at; none is still before N arrived"))
        .param(ParamSpec::real("translation", 0.01).unit("m").range(0, 10)
                   .doc("largest distance from the newest pose that still counts as no movement"))
        .param(ParamSpec::real("rotation", 0.01).unit("rad").range(0, 3.15)
                   .doc("largest rotation angle from the newest pose that still counts"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    detector_.emplace(int(p.integer("frames")), p.real("translation"), p.real("rotation"));
  }

  void process(plexus::StageContext& ctx) override {
    const auto pose = ctx.input<plexus::Pose>("pose");
    plexus::require_valid(*pose, "no_movement '" + ctx.stage_id() + "'");
    NoMovement m = detector_->update(*pose);
    ctx.results().count("no_movement_frames", m.still ? 1 : 0);
    if (m.still && m.still_frames == 1) ctx.results().count("stops");
    ctx.results().record("translation", m.translation);
    ctx.results().record("rotation", m.rotation);
    ctx.output("no_movement", std::move(m));
  }

 private:
  std::optional<NoMovementDetector> detector_;
};

PluginManifest manifest() {
  PluginManifest m("visual_odometry");
  m.stage<VisualOdometryStage>();
  m.stage<NoMovementStage>();
  m.port_type<NoMovement>("no_movement's decision: still (the last N poses within the "
                          "thresholds), still_frames, window, translation (m), rotation (rad)");
  return m;
}

}  // namespace
}  // namespace plexus::trackers

PLEXUS_PLUGIN(plexus::trackers::manifest)
