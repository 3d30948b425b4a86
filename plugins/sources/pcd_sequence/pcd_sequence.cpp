// pcd_sequence.cpp — the pcd_sequence source stage and the plugin's manifest.
#include "pcd_sequence.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <thread>

#include <plexus/error.hpp>
#include <plexus/file_glob.hpp>
#include <plexus/plugin_export.hpp>
#include <plexus/types/cloud.hpp>
#include <plexus/types/labels.hpp>
#include <plexus/types/pose.hpp>

namespace plexus::sources {

namespace fs = std::filesystem;

namespace {
constexpr const char* kCameraFrame = "camera";
// The frame rate assumed for stamps when neither the poses file nor rate_hz gives time.
constexpr double kDefaultStampRateHz = 30.0;
}  // namespace

plexus::StageContract PcdSequence::contract() {
  using plexus::ParamSpec;
  return plexus::ContractBuilder("pcd_sequence", plexus::StageKind::source)
      .doc("Replays PCD files (ascii, binary, binary_compressed) one per frame, in lexicographic "
           "order of their names, with optional world-from-camera poses from a TUM-ordered file "
           "or a lepp3 recording's params.txt, and the files' `label` field as ground truth.")
      .output<plexus::Cloud>("cloud",
                             "x, y, z of the file in frame \"camera\"; organized (width x height, "
                             "NaN kept) when the file is")
          .has(plexus::property::frame, kCameraFrame)
      .output<plexus::Pose>("pose",
                            "world from camera, from `poses` or (format lepp3) params.txt; only "
                            "with one of them")
          .has(plexus::property::frame, plexus::kWorldFrame)
          .has(plexus::property::sensor_frame, kCameraFrame)
          .only_when_set("poses").only_when("format", "lepp3")
      .output<plexus::Labels>("labels",
                              "the file's `label` field, one per cloud point; only for files "
                              "that have one")
      .param(ParamSpec::input_path("path").required().glob().doc(
          "a folder (all *.pcd in it) or a glob on the file name, e.g. data/learn*.pcd"))
      .param(ParamSpec::input_path("poses").doc(
          "one pose per file, in order: 'stamp tx ty tz qx qy qz qw' (TUM) or the 7 columns "
          "without stamp; world from camera; '#' lines and blank lines skipped"))
      .param(ParamSpec::choice("format", "pcd", {"pcd", "lepp3"})
                 .doc("pcd: the clouds alone (poses from `poses`, if given); lepp3: a lepp3 "
                      "recording, poses from params.txt beside the clouds (row frame_num k = "
                      "k-th file in name order; R transposed and orthonormalised; its stamps "
                      "ignored), not together with `poses`"))
      .param(ParamSpec::boolean("loop", false).doc("start again after the last file"))
      .param(ParamSpec::real("rate_hz", 0.0).unit("Hz").at_least(0.0).doc(
          "at most this many frames per second (sleeps); 0 = as fast as possible"))
      .check([](const plexus::Params& p, plexus::ParamProblems& problems) {
        if (p.string("format") == "lepp3" && p.has("poses"))
          problems.add("poses", "format: lepp3 takes the poses from params.txt beside the "
                                "clouds; give either `poses` (with format: pcd) or format: lepp3");
      })
      .build();
}

void PcdSequence::configure(const plexus::Params& params) {
  files_ = plexus::list_files(params.path("path"), "path", "*.pcd");
  const bool loop = params.boolean("loop");
  rate_hz_ = params.real("rate_hz");
  poses_.clear();
  if (params.string("format") == "lepp3") {  // without `poses`: the contract's check
    poses_ = lepp3_poses(files_);
  } else if (params.has("poses")) {
    try {
      poses_ = read_pose_file(params.path("poses"));
    } catch (const plexus::Error& e) {  // reported at the `poses` line of the pipeline file
      throw plexus::ParamError("poses", e.what());
    }
    if (poses_.size() < files_.size())
      throw plexus::ParamError(
          "poses", params.path("poses").string() + " has " + std::to_string(poses_.size()) +
                       " poses but path matches " + std::to_string(files_.size()) +
                       " PCD files (one pose per file, in file order)");
    poses_.resize(files_.size());
  }
  // Without recorded stamps, stamps count frames (stamp_of_frame) and never repeat anyway.
  const bool stamped = !poses_.empty() && poses_.front().stamp;
  playlist_.reset(files_.size(), loop, stamped ? *poses_.front().stamp : 0.0,
                  stamped ? *poses_.back().stamp : 0.0,
                  1.0 / (rate_hz_ > 0 ? rate_hz_ : kDefaultStampRateHz));
  frames_emitted_ = 0;
}

std::vector<StampedPose> lepp3_poses(const std::vector<fs::path>& files) {
  const fs::path file = files.front().parent_path() / "params.txt";
  std::vector<Lepp3Row> rows;
  try {
    rows = read_lepp3_params(file);
  } catch (const plexus::Error& e) {  // format: lepp3 is what asked for this file
    throw plexus::ParamError("format", std::string(e.what()) +
                                           " (format: lepp3 reads the poses from params.txt "
                                           "beside the clouds)");
  }
  // Row frame_num k is the pose of the k-th file in name order; rows beyond are ignored.
  std::vector<StampedPose> poses(files.size());
  std::vector<bool> found(files.size(), false);
  for (const Lepp3Row& row : rows) {
    if (row.frame_num >= static_cast<std::int64_t>(files.size())) continue;
    poses[static_cast<std::size_t>(row.frame_num)] = row.pose;
    found[static_cast<std::size_t>(row.frame_num)] = true;
  }
  for (std::size_t i = 0; i < files.size(); ++i)
    if (!found[i])
      throw plexus::ParamError(
          "format", file.string() + " has " + std::to_string(rows.size()) +
                        " rows but none with frame_num " + std::to_string(i) + ", the pose of " +
                        files[i].filename().string() + " (row frame_num k is the pose of the "
                        "k-th of the " + std::to_string(files.size()) + " clouds in name order)");
  return poses;
}

double PcdSequence::stamp_of_frame(std::size_t file_index) const {
  if (!poses_.empty() && poses_[file_index].stamp)
    return playlist_.on_this_lap(*poses_[file_index].stamp);
  return static_cast<double>(frames_emitted_) / (rate_hz_ > 0 ? rate_hz_ : kDefaultStampRateHz);
}

void PcdSequence::wait_for_rate() {
  if (rate_hz_ <= 0) return;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz_));
  auto now = std::chrono::steady_clock::now();
  if (frames_emitted_ > 0 && now < next_due_) {
    std::this_thread::sleep_until(next_due_);
    now = next_due_;
  }
  next_due_ = std::max(now, next_due_) + period;
}

void PcdSequence::process(plexus::StageContext& ctx) {
  const std::optional<std::size_t> next = playlist_.next();
  if (!next) {
    ctx.end_of_stream();
    return;
  }
  wait_for_rate();
  const std::size_t index = *next;
  const double stamp = stamp_of_frame(index);
  ctx.set_stamp(stamp);
  ++frames_emitted_;

  auto cloud = std::make_shared<plexus::Cloud>();
  auto labels = std::make_shared<plexus::Labels>();
  const bool has_labels = reader_.read(files_[index], cloud->points, labels->values);
  cloud->frame_id = kCameraFrame;
  cloud->stamp = stamp;
  ctx.output<plexus::Cloud>("cloud", std::shared_ptr<const plexus::Cloud>(std::move(cloud)));
  if (has_labels) {
    labels->frame_id = kCameraFrame;
    labels->stamp = stamp;
    ctx.output<plexus::Labels>("labels", std::shared_ptr<const plexus::Labels>(std::move(labels)));
  }
  if (!poses_.empty()) {
    plexus::Pose pose;
    pose.world_from_sensor = poses_[index].world_from_camera;
    pose.frame_id = plexus::kWorldFrame;
    pose.sensor_frame_id = kCameraFrame;
    pose.stamp = stamp;
    ctx.output("pose", std::move(pose));
  }
  ctx.results().count("frames");
  ctx.results().set("files", static_cast<double>(files_.size()));
}

namespace {

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("pcd_sequence");
  m.stage<PcdSequence>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
