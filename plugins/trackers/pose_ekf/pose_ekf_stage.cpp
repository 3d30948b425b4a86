// pose_ekf_stage.cpp — the pose_ekf tracker stage (seed 003, 4.2.2) and the plugin's manifest:
// odometry, an optional gyro and an optional late visual pose in, the base's pose in the world
// out on every tick.
//
//   ekf: { use: pose_ekf, inputs: { odometry: odom.odometry, imu: imu.imu, visual: vis.odometry } }
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include <Eigen/Cholesky>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "pose_ekf.hpp"

namespace plexus::trackers {
namespace {

// The noise of measurements that carry no covariance of their own.
struct PoseEkfSensorNoise {
  double odometry_sigma_v = 0.05;   // m/s
  double odometry_sigma_w = 0.1;    // rad/s
  double gyro_sigma = 0.02;         // rad/s
  double visual_sigma_xy = 0.05;    // m
  double visual_sigma_yaw = 0.035;  // rad (2°)
};

PoseEkfParams read_filter_params(const plexus::Params& p) {
  PoseEkfParams f;
  f.q_xy = p.real("q_xy");
  f.q_yaw = p.real("q_yaw");
  f.q_v = p.real("q_v");
  f.q_w = p.real("q_w");
  f.initial_sigma_xy = p.real("initial_sigma_xy");
  f.initial_sigma_yaw = p.real("initial_sigma_yaw");
  f.initial_sigma_v = p.real("initial_sigma_v");
  f.initial_sigma_w = p.real("initial_sigma_w");
  f.gate = p.real("gate");
  f.history = p.real("history");
  f.recovery_after = static_cast<int>(p.integer("recovery_after"));
  f.recovery_inflation = p.real("recovery_inflation");
  check_pose_ekf_params(f);
  return f;
}

PoseEkfSensorNoise read_noise(const plexus::Params& p) {
  return {p.real("odometry_sigma_v"), p.real("odometry_sigma_w"), p.real("gyro_sigma"),
          p.real("visual_sigma_xy"), p.real("visual_sigma_yaw")};
}

double yaw_of(const Eigen::Isometry3d& pose) {
  return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
}

bool finite(const plexus::OdometrySample& s) {
  return s.pose.matrix().allFinite() &&
         s.pose_covariance.allFinite() && s.linear.allFinite() && s.angular.allFinite() &&
         s.twist_covariance.allFinite();
}

class PoseEkfStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const PoseEkfParams d;
    const PoseEkfSensorNoise n;
    return plexus::ContractBuilder("pose_ekf", plexus::StageKind::tracker)
        .doc("A planar EKF over (x, y, yaw, v, w) (seed 003, 4.2.2, eqs. 4.1-4.7): a "
             "constant-velocity unicycle predicts; odometry's forward speed and yaw rate (its "
             "twist, else the relative motion between consecutive poses, so the odometry "
             "frame's drift cancels), the gyro's z rate and the visual pose (x, y, yaw) in the "
             "world update, each at its own stamp: a measurement older than the filter rewinds "
             "to the state saved at its stamp and the later ones are replayed, one older than "
             "`history` is dropped. A visual update beyond the chi-square `gate` is rejected; "
             "`recovery_after` rejections in a row multiply P by `recovery_inflation`. Emits the "
             "base's pose on every tick, predicted to the tick's stamp.")
        .input<plexus::Odometry>("odometry", "the base's odometry (any drifting frame), poses "
                                              "and/or twists")
        .optional_input<plexus::ImuSamples>("imu", "gyro samples; the IMU's z is the base's")
        .optional_input<plexus::Odometry>("visual", "visual localisation poses of the base in "
                                                    "the world, late and sometimes wrong")
        .output<plexus::Pose>("pose", "world from base at the tick's stamp; covariance over x, "
                                      "y and yaw (z, roll, pitch zero)")
            .has(property::frame, kWorldFrame)
            .has(property::sensor_frame, "base")
        .param(ParamSpec::real("q_xy", d.q_xy).unit("m²/s").at_least(0)
                   .doc("eq. 4.4: position random walk beyond the unicycle (Q = diag(q) dt)"))
        .param(ParamSpec::real("q_yaw", d.q_yaw).unit("rad²/s").at_least(0)
                   .doc("eq. 4.4: yaw random walk"))
        .param(ParamSpec::real("q_v", d.q_v).unit("m²/s³").at_least(0)
                   .doc("eq. 4.4: forward acceleration noise"))
        .param(ParamSpec::real("q_w", d.q_w).unit("rad²/s³").at_least(0)
                   .doc("eq. 4.4: angular acceleration noise"))
        .param(ParamSpec::real("initial_sigma_xy", d.initial_sigma_xy).unit("m").at_least(0)
                   .doc("the start's position uncertainty (the world is the robot's start)"))
        .param(ParamSpec::real("initial_sigma_yaw", d.initial_sigma_yaw).unit("rad").at_least(0)
                   .doc("the start's yaw uncertainty"))
        .param(ParamSpec::real("initial_sigma_v", d.initial_sigma_v).unit("m/s").at_least(0)
                   .doc("the start's speed uncertainty"))
        .param(ParamSpec::real("initial_sigma_w", d.initial_sigma_w).unit("rad/s").at_least(0)
                   .doc("the start's yaw-rate uncertainty"))
        .param(ParamSpec::real("odometry_sigma_v", n.odometry_sigma_v).unit("m/s")
                   .range(1e-6, 10)
                   .doc("eq. 4.5's R for odometry's speed when its twist covariance is zero"))
        .param(ParamSpec::real("odometry_sigma_w", n.odometry_sigma_w).unit("rad/s")
                   .range(1e-6, 10).doc("R for odometry's yaw rate when its covariance is zero"))
        .param(ParamSpec::real("gyro_sigma", n.gyro_sigma).unit("rad/s").range(1e-6, 10)
                   .doc("R for the gyro's z rate"))
        .param(ParamSpec::real("visual_sigma_xy", n.visual_sigma_xy).unit("m").range(1e-6, 10)
                   .doc("R for the visual x and y when the sample's covariance is zero"))
        .param(ParamSpec::real("visual_sigma_yaw", n.visual_sigma_yaw).unit("rad")
                   .range(1e-6, 10)
                   .doc("R for the visual yaw when the sample's covariance is zero"))
        .param(ParamSpec::real("gate", d.gate).range(0.01, 1e6)
                   .doc("chi-square threshold (3 dof) on a visual update's squared Mahalanobis "
                        "distance; 11.34 = 99 %"))
        .param(ParamSpec::real("history", d.history).unit("s").range(0, 10)
                   .doc("how far back a late measurement is still fused at its stamp"))
        .param(ParamSpec::integer("recovery_after", d.recovery_after).range(1, 1000)
                   .doc("gated visual updates in a row that inflate the covariance"))
        .param(ParamSpec::real("recovery_inflation", d.recovery_inflation).range(1, 1e6)
                   .doc("the factor P is multiplied by then (100: sigma x 10)"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_filter_params(p); }))
        .build();
  }

  void configure(const plexus::Params& params) override {
    ekf_.emplace(read_filter_params(params));
    noise_ = read_noise(params);
  }

  void process(plexus::StageContext& ctx) override {
    const auto odometry = ctx.input<plexus::Odometry>("odometry");
    const auto imu = ctx.input<plexus::ImuSamples>("imu");
    const auto visual = ctx.input<plexus::Odometry>("visual");
    stage_id_ = ctx.stage_id();
    measurements_.clear();
    double latest = odometry->to;
    add_odometry(*odometry, latest);
    if (imu) add_imu(*imu, latest);
    if (visual) add_visual(*visual, latest);
    std::stable_sort(measurements_.begin(), measurements_.end(),
                     [](const PoseEkfMeasurement& a, const PoseEkfMeasurement& b) {
                       return a.stamp < b.stamp;
                     });

    plexus::Results& r = ctx.results();
    const PoseEkfCounts before = ekf_->counts();
    for (const PoseEkfMeasurement& m : measurements_) {
      const PoseEkfOutcome o = ekf_->add(m);
      if (m.kind != PoseEkfMeasurement::Kind::pose || o.status == PoseEkfOutcome::Status::dropped)
        continue;
      r.record("innovation", o.innovation.head<2>().norm());
      r.record("mahalanobis", o.mahalanobis2);
    }
    const PoseEkfCounts& after = ekf_->counts();
    r.count("accepted", after.accepted - before.accepted);
    r.count("gated", after.gated - before.gated);
    r.count("delayed", after.delayed - before.delayed);
    r.count("dropped", after.dropped - before.dropped);
    r.count("recoveries", after.recoveries - before.recoveries);

    const double stamp = ctx.tick_stamp().value_or(latest);
    if (!std::isfinite(stamp)) fail("the tick's stamp is not finite");
    require_forward("tick", stamp, last_tick_);
    ctx.output("pose", to_pose(ekf_->estimate_at(stamp)));
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw plexus::Error("pose_ekf '" + stage_id_ + "': " + what);
  }
  static std::string at(const std::string& what, double stamp) {
    std::ostringstream s;
    s.precision(9);
    s << what << " (" << stamp << " s)";
    return s.str();
  }
  void require_forward(const char* stream, double stamp, std::optional<double>& last) const {
    if (last && stamp < *last) {
      std::ostringstream s;
      s.precision(9);
      s << stream << " stamps run backwards: " << stamp << " s after " << *last << " s";
      fail(s.str());
    }
    last = stamp;
  }

  void add_odometry(const plexus::Odometry& odometry, double& latest) {
    for (const plexus::OdometrySample& s : odometry.samples) {
      if (!finite(s)) fail(at("odometry sample holds a NaN or infinity", s.stamp));
      const std::optional<double> previous = last_odometry_;
      require_forward("odometry", s.stamp, last_odometry_);
      latest = std::max(latest, s.stamp.seconds());
      if (s.has_twist) {
        const double var_v = s.twist_covariance(0, 0) > 0
                                 ? s.twist_covariance(0, 0)
                                 : noise_.odometry_sigma_v * noise_.odometry_sigma_v;
        const double var_w = s.twist_covariance(5, 5) > 0
                                 ? s.twist_covariance(5, 5)
                                 : noise_.odometry_sigma_w * noise_.odometry_sigma_w;
        measurements_.push_back(PoseEkfMeasurement::velocity(s.stamp, s.linear.x(),
                                                             s.angular.z(), var_v, var_w));
      } else if (s.has_pose && previous_pose_ && s.stamp > *previous) {
        const Eigen::Vector2d vw =
            velocity_from_poses(*previous_pose_, s.pose, s.stamp - *previous);
        measurements_.push_back(PoseEkfMeasurement::velocity(
            s.stamp, vw(0), vw(1), noise_.odometry_sigma_v * noise_.odometry_sigma_v,
            noise_.odometry_sigma_w * noise_.odometry_sigma_w));
      }
      if (s.has_pose) previous_pose_ = s.pose;
      else previous_pose_.reset();
    }
  }

  void add_imu(const plexus::ImuSamples& imu, double& latest) {
    latest = std::max(latest, imu.to);
    for (const plexus::ImuSample& s : imu.samples) {
      if (!s.angular_velocity.allFinite())
        fail(at("imu sample holds a NaN or infinity", s.stamp));
      require_forward("imu", s.stamp, last_imu_);
      latest = std::max(latest, s.stamp.seconds());
      measurements_.push_back(PoseEkfMeasurement::yaw_rate(
          s.stamp, s.angular_velocity.z(), noise_.gyro_sigma * noise_.gyro_sigma));
    }
  }

  void add_visual(const plexus::Odometry& visual, double& latest) {
    if (!visual.samples.empty() && visual.frame_id != kWorldFrame)
      fail("visual poses are in '" + visual.frame_id + "', not in '" + kWorldFrame + "'");
    for (const plexus::OdometrySample& s : visual.samples) {
      if (!finite(s)) fail(at("visual sample holds a NaN or infinity", s.stamp));
      if (!s.has_pose) fail(at("visual sample has no pose", s.stamp));
      require_forward("visual", s.stamp, last_visual_);
      latest = std::max(latest, s.stamp.seconds());
      const int idx[3] = {0, 1, 5};  // x, y, yaw of (x, y, z, roll, pitch, yaw)
      Eigen::Matrix3d R;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R(i, j) = s.pose_covariance(idx[i], idx[j]);
      if (R.isZero(0)) {
        R.setZero();
        R.diagonal() << noise_.visual_sigma_xy * noise_.visual_sigma_xy,
            noise_.visual_sigma_xy * noise_.visual_sigma_xy,
            noise_.visual_sigma_yaw * noise_.visual_sigma_yaw;
      } else if (R.llt().info() != Eigen::Success) {
        fail(at("visual sample's x, y, yaw covariance is not positive definite", s.stamp));
      }
      const Eigen::Vector3d& t = s.pose.translation();
      measurements_.push_back(PoseEkfMeasurement::pose(s.stamp, t.x(), t.y(), yaw_of(s.pose), R));
    }
  }

  static plexus::Pose to_pose(const PoseEkfEstimate& e) {
    plexus::Pose p;
    p.world_from_sensor = Eigen::Translation3d(e.x(0), e.x(1), 0) *
                          Eigen::AngleAxisd(e.x(2), Eigen::Vector3d::UnitZ());
    const int idx[3] = {0, 1, 5};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p.covariance(idx[i], idx[j]) = e.P(i, j);
    p.frame_id = kWorldFrame;
    p.sensor_frame_id = "base";
    p.stamp = e.stamp;
    return p;
  }

  std::optional<PoseEkf> ekf_;
  PoseEkfSensorNoise noise_;
  std::string stage_id_;
  std::vector<PoseEkfMeasurement> measurements_;
  std::optional<Eigen::Isometry3d> previous_pose_;
  std::optional<double> last_odometry_, last_imu_, last_visual_, last_tick_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("pose_ekf");
  m.stage<PoseEkfStage>();
  return m;
}

}  // namespace
}  // namespace plexus::trackers

PLEXUS_PLUGIN(plexus::trackers::manifest)
