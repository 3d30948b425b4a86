// rgbd_odometry_stage.cpp — OpenCV's own cv::rgbd::RgbdOdometry (opencv_contrib's rgbd module:
// dense photometric and depth alignment over an image pyramid) as a tracker stage, the anchor
// plexus's visual_odometry is measured against (seed 002, IV).
//
//   vo:     { use: visual_odometry, inputs: { color: cam.color, depth: cam.depth } }
//   anchor: { use: rgbd_odometry,   inputs: { color: cam.color, depth: cam.depth } }
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/rgbd.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::trackers {
namespace {

constexpr const char* kOdomFrame = "odom";

struct RgbdParams {
  bool keyframe = false;
  double min_depth = 0.3, max_depth = 4.0, max_depth_diff = 0.07, max_points_part = 0.07;
  double max_translation = 0.15, max_rotation = 15.0;
  double keyframe_translation = 0.1, keyframe_rotation = 5.0;
  int report_after = 3;
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
};

RgbdParams read_params(const plexus::Params& p) {
  RgbdParams r;
  r.keyframe = p.string("mode") == "keyframe";
  r.min_depth = p.real("min_depth");
  r.max_depth = p.real("max_depth");
  r.max_depth_diff = p.real("max_depth_diff");
  r.max_points_part = p.real("max_points_part");
  r.max_translation = p.real("max_translation");
  r.max_rotation = p.real("max_rotation");
  r.keyframe_translation = p.real("keyframe_translation");
  r.keyframe_rotation = p.real("keyframe_rotation");
  r.report_after = int(p.integer("failures_reported_after"));
  if (r.min_depth >= r.max_depth)
    throw plexus::ParamError("max_depth", "must be greater than min_depth");
  const auto& q = p.numbers("initial_pose");
  const Eigen::Quaterniond rotation(q[6], q[3], q[4], q[5]);
  if (!(rotation.norm() > 1e-9))
    throw plexus::ParamError("initial_pose", "the quaternion (qx, qy, qz, qw) is zero");
  r.initial = Eigen::Translation3d(q[0], q[1], q[2]) * rotation.normalized();
  return r;
}

// CV_32FC1 metres; no return (0, NaN, outside the range) is 0, which RgbdOdometry ignores.
cv::Mat metres_of(const plexus::DepthImage& d, double min_depth, double max_depth) {
  cv::Mat m = plexus::depth_in_metres(d);
  m.forEach<float>([&](float& z, const int*) {
    if (!(z >= min_depth && z <= max_depth)) z = 0.0f;
  });
  return m;
}

double angle_deg(const Eigen::Isometry3d& t) {
  return std::abs(Eigen::AngleAxisd(t.linear()).angle()) * 180.0 / M_PI;
}

class RgbdOdometryStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const RgbdParams d;
    return plexus::ContractBuilder("rgbd_odometry", plexus::StageKind::tracker)
        .doc("OpenCV's own cv::rgbd::RgbdOdometry (opencv_contrib's rgbd module): the dense "
             "alignment of intensity and depth between the current frame and a reference over "
             "an image pyramid. `frame_to_frame` aligns with the previous frame; `keyframe` "
             "keeps the reference until the motion from it exceeds `keyframe_translation` or "
             "`keyframe_rotation` (each fit starts from the last one). A failed fit (too few "
             "valid points, or a motion beyond max_translation / max_rotation) keeps the last "
             "pose, counts a failure and makes the frame the new reference. The anchor "
             "visual_odometry is compared with; no covariance (zero: unknown).")
        .input<plexus::ColorImage>("color", "the colour image (CV_8UC3, BGR)")
        .input<plexus::DepthImage>("depth", "the depth registered to the colour image: same size "
                                            "and intrinsics")
        .output<plexus::Pose>("pose", "the camera's pose in the odometry frame \"odom\" (the "
                                      "start, or initial_pose)")
            .has(property::frame, kOdomFrame)
            .has(property::sensor_frame, "camera")
        .param(ParamSpec::choice("mode", "frame_to_frame", {"frame_to_frame", "keyframe"})
                   .doc("the reference: the previous frame, or a keyframe kept while the motion "
                        "from it is small"))
        .param(ParamSpec::real("min_depth", d.min_depth).unit("m").range(0, 100)
                   .doc("nearer depth counts as no return"))
        .param(ParamSpec::real("max_depth", d.max_depth).unit("m").range(0, 100)
                   .doc("farther depth counts as no return (OpenCV's default 4 m)"))
        .param(ParamSpec::real("max_depth_diff", d.max_depth_diff).unit("m").range(1e-4, 10)
                   .doc("largest depth difference of a correspondence"))
        .param(ParamSpec::real("max_points_part", d.max_points_part).range(1e-4, 1)
                   .doc("the fraction of the pixels (highest gradient) used per pyramid level"))
        .param(ParamSpec::real("max_translation", d.max_translation).unit("m").range(1e-4, 100)
                   .doc("a larger motion between reference and frame counts as a failure"))
        .param(ParamSpec::real("max_rotation", d.max_rotation).unit("deg").range(0.01, 180)
                   .doc("a larger rotation between reference and frame counts as a failure"))
        .param(ParamSpec::real("keyframe_translation", d.keyframe_translation).unit("m")
                   .range(0, 100).doc("`keyframe`: a new keyframe beyond this distance"))
        .param(ParamSpec::real("keyframe_rotation", d.keyframe_rotation).unit("deg")
                   .range(0, 180).doc("`keyframe`: a new keyframe beyond this rotation"))
        .param(ParamSpec::integer("failures_reported_after", 3).range(1, 1000)
                   .doc("this many failed frames in a row count one `failure_runs`"))
        .param(ParamSpec::numbers("initial_pose", {0, 0, 0, 0, 0, 0, 1}).size(7)
                   .doc("odom from camera at the first frame: tx ty tz (m) qx qy qz qw, TUM's "
                        "order"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_params(p); }))
        .build();
  }

  void configure(const plexus::Params& params) override {
    p_ = read_params(params);
    odom_from_camera_ = p_.initial;
    reference_.reset();
  }

  void process(plexus::StageContext& ctx) override {
    const auto color = ctx.input<plexus::ColorImage>("color");
    const auto depth = ctx.input<plexus::DepthImage>("depth");
    const std::string who = "rgbd_odometry '" + ctx.stage_id() + "'";
    plexus::require_registered(*color, *depth, who);
    const plexus::PinholeIntrinsics& k = color->intrinsics;
    Frame now;
    cv::cvtColor(color->image, now.gray, cv::COLOR_BGR2GRAY);
    try {
      now.depth = metres_of(*depth, p_.min_depth, p_.max_depth);
    } catch (const plexus::Error& e) {
      throw plexus::Error(who + ": " + e.what());
    }

    plexus::Results& r = ctx.results();
    if (!odometry_ || !plexus::same_intrinsics(k, intrinsics_)) make_odometry(k);
    bool failed = false, new_reference = !reference_;
    if (reference_) {
      cv::Mat rt, init;
      cv::eigen2cv(Eigen::Matrix4d(reference_from_last_.matrix()), init);
      bool ok = false;
      try {
        ok = odometry_->compute(now.gray, now.depth, cv::Mat(), reference_->gray,
                                reference_->depth, cv::Mat(), rt, init);
      } catch (const cv::Exception& e) {
        throw plexus::Error(who + ": RgbdOdometry: " + e.what());
      }
      if (ok) {
        Eigen::Matrix4d m;
        cv::cv2eigen(rt, m);
        Eigen::Isometry3d reference_from_now(m);
        odom_from_camera_ = odom_from_reference_ * reference_from_now;
        reference_from_last_ = reference_from_now;
        new_reference = !p_.keyframe ||
                        reference_from_now.translation().norm() > p_.keyframe_translation ||
                        angle_deg(reference_from_now) > p_.keyframe_rotation;
        r.record("step_translation", reference_from_now.translation().norm());
      } else {
        failed = true;
        new_reference = true;
      }
    }
    if (new_reference) {
      reference_ = std::move(now);
      odom_from_reference_ = odom_from_camera_;
      reference_from_last_ = Eigen::Isometry3d::Identity();
      r.count("keyframes");
    }
    r.count("failures", failed ? 1 : 0);
    run_ = failed ? run_ + 1 : 0;
    if (run_ == p_.report_after) r.count("failure_runs");
    if (run_ > longest_run_) {
      longest_run_ = run_;
      r.set("longest_failure_run", double(longest_run_));
    }

    plexus::Pose pose;
    pose.world_from_sensor = odom_from_camera_;
    pose.covariance.setZero();
    pose.frame_id = kOdomFrame;
    pose.sensor_frame_id = "camera";
    pose.stamp = color->stamp;
    ctx.output("pose", std::move(pose));
  }

 private:
  struct Frame {
    cv::Mat gray, depth;
  };

  void make_odometry(const plexus::PinholeIntrinsics& k) {
    const cv::Mat camera = (cv::Mat_<float>(3, 3) << float(k.fx), 0, float(k.cx), 0,
                            float(k.fy), float(k.cy), 0, 0, 1);
    odometry_ = cv::rgbd::RgbdOdometry::create(camera, float(p_.min_depth), float(p_.max_depth),
                                               float(p_.max_depth_diff), std::vector<int>(),
                                               std::vector<float>(), float(p_.max_points_part));
    odometry_->setMaxTranslation(p_.max_translation);
    odometry_->setMaxRotation(p_.max_rotation);
    intrinsics_ = k;
    reference_.reset();
  }

  RgbdParams p_;
  cv::Ptr<cv::rgbd::RgbdOdometry> odometry_;
  plexus::PinholeIntrinsics intrinsics_;
  std::optional<Frame> reference_;
  Eigen::Isometry3d odom_from_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d odom_from_reference_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d reference_from_last_ = Eigen::Isometry3d::Identity();
  int run_ = 0;
  int longest_run_ = 0;
};

PluginManifest manifest() {
  PluginManifest m("rgbd_odometry");
  m.stage<RgbdOdometryStage>();
  return m;
}

}  // namespace
}  // namespace plexus::trackers

PLEXUS_PLUGIN(plexus::trackers::manifest)
