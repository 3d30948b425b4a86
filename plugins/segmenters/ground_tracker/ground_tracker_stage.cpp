// ground_tracker_stage.cpp — the ground_tracker stage type and the plugin's manifest.
//
//   merge:  { use: merge_clouds, inputs: { cloud_0: upper.cloud, cloud_1: lower.cloud } }
//   ground: { use: ground_tracker, inputs: { cloud: merge.cloud },
//             params: { range: 3.0, ground_threshold: 0.05, reacquire_after: 15 } }
//   # ground.obstacles: the points more than 5 cm off the ground, in frame "ground"
#include <cmath>
#include <string>

#include "ground_plane.hpp"
#include "ground_tracker.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::segmenters {
namespace {

constexpr double kDeg = M_PI / 180.0;

GroundTrackerOptions read_options(const plexus::Params& p) {
  GroundTrackerOptions o;
  o.range = p.real("range");
  o.track_band = p.real("track_band");
  o.reacquire_range = p.real("reacquire_range");
  o.distance_threshold = p.real("distance_threshold");
  o.max_iterations = static_cast<int>(p.integer("max_iterations"));
  o.max_points = static_cast<std::size_t>(p.integer("max_points"));
  o.min_inliers = static_cast<std::size_t>(p.integer("min_inliers"));
  o.max_tilt = p.real("max_tilt") * kDeg;
  o.candidates = static_cast<int>(p.integer("candidates"));
  o.reacquire_after = static_cast<int>(p.integer("reacquire_after"));
  o.kalman.process_sigma = {p.real("sway_tilt_x") * kDeg, p.real("sway_tilt_y") * kDeg,
                            p.real("sway_height")};
  o.kalman.measurement_sigma = {p.real("measurement_tilt") * kDeg,
                                p.real("measurement_tilt") * kDeg, p.real("measurement_height")};
  o.kalman.gate = p.real("gate");
  o.kalman.max_prediction_sigma = {p.real("max_sigma_tilt") * kDeg, p.real("max_sigma_tilt") * kDeg,
                                   p.real("max_sigma_height")};
  o.reacquire_window = p.real("reacquire_window");
  if (o.min_inliers > o.max_points)
    throw plexus::ParamError("min_inliers", "min_inliers exceeds max_points, the points RANSAC "
                                            "sees: no plane could ever be accepted");
  return o;
}

class GroundTrackerStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    const GroundTrackerOptions d;
    return plexus::ContractBuilder("ground_tracker", plexus::StageKind::segmenter)
        .doc("Tracks the ground plane and removes it (seed 002, III): RANSAC "
             "(pcl::SACSegmentation) on the finite points within `range` of the origin and "
             "`track_band` of the predicted plane, a Kalman filter on (tilt_x, tilt_y, height) "
             "with random-walk process noise per state (the walking sway; the prediction's "
             "std capped) and a Mahalanobis gate on the innovation that rejects "
             "height jumps to near-parallel planes such as a vehicle floor 0.15-0.40 m up "
             "(seed 002, V); a gated plane's inliers are removed and the next plane tried, up "
             "to `candidates`. After `reacquire_after` frames without an accepted fit, a fresh "
             "RANSAC on the points within `reacquire_range` re-acquires the ground within "
             "`reacquire_window` of the last height. Outputs "
             "the cloud rectified (ground at z = 0, z up), the points with |z| > "
             "ground_threshold, the plane and the rectification. The input's +z must point "
             "roughly up (merge_clouds's head frame); before the first acquisition a frame is "
             "an error.")
        .input<plexus::Cloud>("cloud", "points in a frame whose +z is roughly up")
        .output<plexus::Cloud>("cloud", "every input point in frame `ground_frame` (ground at "
                                        "z = 0, z up), same organisation, NaN kept")
            .has_from_param(plexus::property::frame, "ground_frame")
            .has_like(plexus::property::organized, "cloud")
        .output<plexus::Cloud>("obstacles", "the finite points with |z| > ground_threshold, "
                                            "rectified, unorganized")
            .has_from_param(plexus::property::frame, "ground_frame")
            .has(plexus::property::organized, "no")
        .output<GroundPlane>("ground", "the filtered plane in the input's frame, its state, "
                                       "covariance and whether this frame's fit was accepted")
            .has_like(plexus::property::frame, "cloud")
        .output<plexus::Pose>("rectification", "ground frame from the input's frame: "
                                               "world_from_sensor maps input points to "
                                               "rectified ones; frame_id = ground_frame")
            .has_from_param(plexus::property::frame, "ground_frame")
        .param(ParamSpec::real("range", d.range).unit("m").at_least(0.1)
                   .doc("tracking fits use the finite points this near the origin"))
        .param(ParamSpec::real("track_band", d.track_band).unit("m").at_least(0)
                   .doc("tracking fits use only the points this near the predicted plane (0: "
                        "all): under seed 002's lowest vehicle floor, 0.15 m, so the ground strip "
                        "at the feet is found with the vehicle floor filling the view"))
        .param(ParamSpec::real("reacquire_range", d.reacquire_range).unit("m").at_least(0.1)
                   .doc("acquisition and re-acquisition fit the nearest patch: the points this "
                        "near the origin"))
        .param(ParamSpec::real("distance_threshold", d.distance_threshold).unit("m")
                   .range(0.001, 0.5).doc("RANSAC inlier distance"))
        .param(ParamSpec::integer("max_iterations", d.max_iterations).range(1, 100000)
                   .doc("RANSAC iterations per candidate plane"))
        .param(ParamSpec::integer("max_points", static_cast<std::int64_t>(d.max_points))
                   .range(100, 10000000)
                   .doc("nearby points sampled evenly for RANSAC (its cost is linear in them)"))
        .param(ParamSpec::integer("min_inliers", static_cast<std::int64_t>(d.min_inliers))
                   .at_least(3).doc("sampled inliers a candidate plane needs"))
        .param(ParamSpec::real("max_tilt", d.max_tilt / kDeg).unit("deg").range(0, 89)
                   .doc("a candidate's normal further than this from +z is not ground"))
        .param(ParamSpec::integer("candidates", d.candidates).range(1, 10)
                   .doc("planes tried per frame: each rejected one's inliers are removed "
                        "before the next RANSAC"))
        .param(ParamSpec::integer("reacquire_after", d.reacquire_after).range(1, 100000)
                   .doc("frames in a row without an accepted fit before re-acquiring"))
        .param(ParamSpec::real("reacquire_window", d.reacquire_window).unit("m").at_least(0)
                   .doc("a re-acquired plane's height is within this of the last estimate's "
                        "(0: any): under seed 002's lowest vehicle floor, 0.15 m, so standing "
                        "at the vehicle never re-acquires its floor"))
        .param(ParamSpec::real("sway_tilt_x", d.kalman.process_sigma.x() / kDeg).unit("deg")
                   .at_least(0).doc("process noise of tilt_x (the forward sway) per frame, std"))
        .param(ParamSpec::real("sway_tilt_y", d.kalman.process_sigma.y() / kDeg).unit("deg")
                   .at_least(0).doc("process noise of tilt_y (the sideways sway) per frame, std"))
        .param(ParamSpec::real("sway_height", d.kalman.process_sigma.z()).unit("m")
                   .at_least(0).doc("process noise of the height per frame, std"))
        .param(ParamSpec::real("measurement_tilt", d.kalman.measurement_sigma.x() / kDeg)
                   .unit("deg").at_least(1e-6).doc("a RANSAC plane's tilt noise, std"))
        .param(ParamSpec::real("measurement_height", d.kalman.measurement_sigma.z()).unit("m")
                   .at_least(1e-6).doc("a RANSAC plane's height noise, std"))
        .param(ParamSpec::real("max_sigma_tilt", d.kalman.max_prediction_sigma.x() / kDeg)
                   .unit("deg").at_least(1e-6)
                   .doc("the predicted tilt's std stops growing here while no fit is accepted"))
        .param(ParamSpec::real("max_sigma_height", d.kalman.max_prediction_sigma.z()).unit("m")
                   .at_least(1e-6)
                   .doc("the predicted height's std stops growing here while no fit is "
                        "accepted: the gate stays under a vehicle floor 0.15 m up"))
        .param(ParamSpec::real("gate", d.kalman.gate).at_least(0)
                   .doc("largest Mahalanobis distance squared of an accepted innovation "
                        "(chi-square, 3 dof: 11.34 is 99 %)"))
        .param(ParamSpec::real("ground_threshold", 0.05).unit("m").at_least(0)
                   .doc("points with |z| <= this are ground (seed 002, III)"))
        .param(ParamSpec::string("ground_frame", "ground")
                   .doc("frame id of the rectified clouds and the rectification's parent"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_options(p); }))
        .build();
  }

  void configure(const plexus::Params& p) override {
    tracker_ = GroundTracker(read_options(p));
    ground_threshold_ = p.real("ground_threshold");
    ground_frame_ = p.string("ground_frame");
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    GroundStep step = tracker_.step(*cloud);
    auto& results = ctx.results();
    results.record("accepted", step.accepted ? 1.0 : 0.0);
    results.count("gated", step.gated);
    results.count("too_tilted", step.too_tilted);
    results.record("outside_band_points", double(step.outside_band));
    results.count("acquired", step.acquired ? 1 : 0);
    results.count("reacquired", step.reacquired ? 1 : 0);
    if (!step.has_ground)
      throw plexus::Error("no ground acquired yet: no plane of at least min_inliers points "
                          "within max_tilt of +z among the points within reacquire_range");
    results.record("height", step.plane.height);
    results.record("tilt_x_deg", step.plane.tilt_x / kDeg);
    results.record("tilt_y_deg", step.plane.tilt_y / kDeg);

    const Eigen::Isometry3d t = rectification(step.plane);
    const Eigen::Matrix3f r = t.linear().cast<float>();
    const Eigen::Vector3f shift = t.translation().cast<float>();
    plexus::Cloud rectified, obstacles;
    rectified.frame_id = obstacles.frame_id = ground_frame_;
    rectified.stamp = obstacles.stamp = cloud->stamp;
    rectified.points = cloud->points;
    std::size_t ground_points = 0;
    for (auto& p : rectified.points.points) {
      const Eigen::Vector3f q = r * Eigen::Vector3f(p.x, p.y, p.z) + shift;
      p = pcl::PointXYZ(q.x(), q.y(), q.z());
      if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z())) continue;
      if (std::abs(q.z()) <= ground_threshold_)
        ++ground_points;
      else
        obstacles.points.push_back(p);
    }
    results.record("ground_points", double(ground_points));
    results.record("obstacle_points", double(obstacles.size()));

    plexus::Pose pose;
    pose.world_from_sensor = t;
    pose.frame_id = ground_frame_;
    pose.sensor_frame_id = cloud->frame_id;
    pose.stamp = cloud->stamp;
    ctx.output("cloud", std::move(rectified));
    ctx.output("obstacles", std::move(obstacles));
    ctx.output("ground", std::move(step.plane));
    ctx.output("rectification", std::move(pose));
  }

 private:
  GroundTracker tracker_;
  double ground_threshold_ = 0.05;
  std::string ground_frame_ = "ground";
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("ground_tracker");
  m.stage<GroundTrackerStage>();
  m.port_type<GroundPlane>("the tracked ground plane n . p + d = 0 (n up, d the height above "
                           "it), its Kalman state (tilt_x, tilt_y, height) and covariance, "
                           "whether this frame's fit was accepted (ground_tracker)");
  return m;
}

}  // namespace
}  // namespace plexus::segmenters

PLEXUS_PLUGIN(plexus::segmenters::manifest)
