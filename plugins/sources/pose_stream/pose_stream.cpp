// plugins/sources/pose_stream/pose_stream.cpp — a trajectory file replayed as a timed stream
// (seed 003: the robot's odometry, the visual localisation and the ground truth are all pose
// streams at their own rates).
//
//   clock: camera
//   stages:
//     camera: { use: depth_images, params: { path: tum_fr1_rpy, layout: tum } }
//     truth:  { use: pose_stream, params: { path: tum_fr1_rpy/groundtruth.txt, frame_id: world } }
//     visual: { use: pose_stream, params: { path: vo.txt, frame_id: world, delay: 0.1 } }
//
// With a clock, every tick emits the samples stamped in (previous tick, this tick] (a sample
// `delay` seconds late: on the first tick at or after stamp + delay), often none; the stream
// ends after its last sample and is empty from then on. Without a clock (this is the clock, or
// the pipeline names none) it plays one sample per tick and stamps the tick with it.
#include <cmath>
#include <string>
#include <vector>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/sample_stream.hpp"
#include "plexus/types/odometry.hpp"
#include "pose_file.hpp"

namespace plexus::sources {
namespace {

class PoseStream final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("pose_stream", plexus::StageKind::source)
        .doc("A trajectory file in TUM order (`stamp tx ty tz qx qy qz qw` per line, seconds, "
             "metres, the quaternion's scalar last; '#' lines skipped) as a timed stream of "
             "poses: with the pipeline's `clock:`, each tick emits the samples stamped in "
             "(previous tick, this tick] (a sample `delay` s late on the first tick at or after "
             "stamp + delay), usually several or none, and the stream ends after the last one; "
             "without a clock, one sample per tick, stamping the tick. For odometry, a visual "
             "localisation or a ground truth. A malformed line, a stamp that does not increase "
             "or a quaternion that is not a unit one is an error naming the file and line.")
        .output<plexus::Odometry>("poses",
                                  "this tick's samples (has_pose, no twist): frame_id from "
                                  "child_frame_id, covariance from the sigmas (zero: unknown), "
                                  "from / to the interval they cover")
        .param(ParamSpec::input_path("path").doc("the trajectory file"))
        .param(ParamSpec::string("frame_id", "odom")
                   .doc("the frame the poses are in (odom for odometry, world for a "
                        "localisation or a ground truth)"))
        .param(ParamSpec::string("child_frame_id", "base").doc("the frame that moves"))
        .param(ParamSpec::real("delay", 0.0)
                   .unit("s")
                   .range(0.0, 10.0)
                   .doc("how long after its stamp a sample arrives (a localisation's latency); "
                        "it keeps its own stamp"))
        .param(ParamSpec::real("time_offset", 0.0)
                   .unit("s")
                   .doc("added to every stamp of the file, to put it on the clock's time base"))
        .param(ParamSpec::real("position_sigma", 0.0)
                   .unit("m")
                   .at_least(0.0)
                   .doc("standard deviation of x, y, z on the samples' covariance; 0: unknown"))
        .param(ParamSpec::real("rotation_sigma", 0.0)
                   .unit("rad")
                   .at_least(0.0)
                   .doc("standard deviation of roll, pitch, yaw on the covariance; 0: unknown"))
        .check(plexus::check_by_throwing(&read_trajectory))
        .build();
  }

  // The file's poses, each with a stamp that increases; problems are ParamErrors on `path`.
  static std::vector<StampedPose> read_trajectory(const plexus::Params& p) {
    const std::string file = p.path("path").string();
    std::vector<StampedPose> poses;
    try {
      poses = read_pose_file(p.path("path"));
    } catch (const plexus::Error& e) {
      throw plexus::ParamError("path", e.what());
    }
    if (poses.empty()) throw plexus::ParamError("path", file + " holds no pose");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const std::string where = file + ":" + std::to_string(poses[i].line) + ": ";
      if (!poses[i].stamp)
        throw plexus::ParamError("path", where + "a pose without a stamp; a pose stream needs "
                                 "'stamp tx ty tz qx qy qz qw' lines");
      if (i > 0 && !(*poses[i].stamp > *poses[i - 1].stamp))
        throw plexus::ParamError("path", where + "stamp " + plexus::format_number(*poses[i].stamp) +
                                 " does not increase (line " + std::to_string(poses[i - 1].line) +
                                 " has " + plexus::format_number(*poses[i - 1].stamp) + ")");
    }
    return poses;
  }

  void configure(const plexus::Params& p) override {
    poses_ = read_trajectory(p);
    const double offset = p.real("time_offset");
    std::vector<double> stamps;
    for (auto& pose : poses_) {
      pose.stamp = *pose.stamp + offset;
      stamps.push_back(*pose.stamp);
    }
    cursor_ = plexus::SampleCursor(std::move(stamps));
    frame_id_ = p.string("frame_id");
    child_frame_id_ = p.string("child_frame_id");
    delay_ = p.real("delay");
    const double ps = p.real("position_sigma"), rs = p.real("rotation_sigma");
    covariance_.setZero();
    covariance_.diagonal() << ps * ps, ps * ps, ps * ps, rs * rs, rs * rs, rs * rs;
  }

  void process(plexus::StageContext& ctx) override {
    if (cursor_.done()) return ctx.end_of_stream();
    plexus::SampleBatch batch;
    try {
      batch = cursor_.next(ctx.tick_stamp(), delay_);
    } catch (const plexus::Error& e) {
      throw plexus::Error(ctx.stage_id() + ": " + e.what());
    }
    if (!ctx.tick_stamp()) ctx.set_stamp(batch.to);  // the clock, or no clock
    plexus::Odometry out;
    out.frame_id = frame_id_;
    out.child_frame_id = child_frame_id_;
    out.from = batch.from;
    out.to = batch.to;
    for (std::size_t i = batch.begin; i < batch.end; ++i) {
      plexus::OdometrySample s;
      s.stamp = *poses_[i].stamp;
      s.pose = poses_[i].world_from_camera;
      s.pose_covariance = covariance_;
      out.samples.push_back(s);
    }
    ctx.results().record("samples", static_cast<double>(out.samples.size()));
    ctx.output("poses", std::move(out));
  }

 private:
  std::vector<StampedPose> poses_;
  plexus::SampleCursor cursor_;
  std::string frame_id_, child_frame_id_;
  double delay_ = 0.0;
  Eigen::Matrix<double, 6, 6> covariance_ = Eigen::Matrix<double, 6, 6>::Zero();
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("pose_stream");
  m.stage<PoseStream>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
