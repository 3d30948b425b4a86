// visual_odometry_test.cpp — the rigid RANSAC fit, visual_odometry on a rendered textured room
// of known motion, its registration check, no_movement's window, and the real TUM fr1/rpy frames.
//
//   ctest --test-dir build -R visual_odometry_test --output-on-failure
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "no_movement.hpp"
#include "plexus/camera_mount.hpp"
#include "plexus/rgbd.hpp"
#include "../common/textured_room.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/pose.hpp"
#include "visual_odometry.hpp"

namespace plexus::trackers {
namespace {

using plexus::testing::StageHarness;

double angle_of(const Eigen::Matrix3d& R) { return std::abs(Eigen::AngleAxisd(R).angle()); }

using plexus::trackers::testing::TexturedRoom;

const PinholeIntrinsics kVga{525, 525, 319.5, 239.5};

// Runs visual_odometry over `frames` rendered views, the camera's pose at frame i being
// motion(i); returns the largest translation and rotation error against it.
struct SyntheticRun {
  double max_translation_error = 0;
  double max_rotation_error = 0;
  std::int64_t keyframes = 0;
  std::int64_t failures = 0;
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
};
template <class Motion>
SyntheticRun run_synthetic(int frames, Motion motion, const std::string& params = "{}") {
  TexturedRoom room;
  StageHarness vo("visual_odometry", params);
  SyntheticRun out;
  for (int i = 0; i < frames; ++i) {
    ColorImage color;
    DepthImage depth;
    const Eigen::Isometry3d truth = motion(i);
    room.render(truth, kVga, 640, 480, color, depth);
    color.stamp = depth.stamp = i / 30.0;
    vo.set_input("color", color);
    vo.set_input("depth", depth);
    vo.run();
    const auto pose = vo.output<Pose>("pose");
    EXPECT_EQ(pose->frame_id, "odom");
    EXPECT_EQ(pose->sensor_frame_id, "camera");
    EXPECT_EQ(pose->stamp, i / 30.0);
    EXPECT_TRUE(pose->covariance.allFinite());
    const Eigen::Isometry3d error = truth.inverse() * pose->world_from_sensor;
    out.max_translation_error = std::max(out.max_translation_error, error.translation().norm());
    out.max_rotation_error = std::max(out.max_rotation_error, angle_of(error.linear()));
    out.last = pose->world_from_sensor;
  }
  std::cout << frames << " frames: max error " << out.max_translation_error << " m, "
            << out.max_rotation_error * 180 / M_PI << " deg\n";
  const auto& counters = vo.results().counters();
  out.keyframes = counters.count("keyframes") ? counters.at("keyframes") : 0;
  out.failures = counters.count("failures") ? counters.at("failures") : 0;
  return out;
}

Eigen::Isometry3d walk(int i) {
  // forward 2 cm, right 0.5 cm, yaw 0.5° and a 0.2° roll sway per frame
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.005 * i, 0.0, 0.02 * i);
  T.linear() = (Eigen::AngleAxisd(0.5 * M_PI / 180 * i, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.2 * M_PI / 180 * std::sin(0.5 * i), Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  return T;
}

TEST(RigidRansac, RecoversAKnownTransformWithThirtyPercentOutliersExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coord(-2, 2);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.3, -1.2, 2.5);
  std::vector<Eigen::Vector3d> from, to;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p(coord(rng), coord(rng), coord(rng) + 3);
    from.push_back(p);
    if (i % 10 < 3) {  // 30 outliers, each at least 0.5 m off
      Eigen::Vector3d off(coord(rng), coord(rng), coord(rng));
      off = off.normalized() * (0.5 + std::abs(coord(rng)));
      to.push_back(T * p + off);
    } else {
      to.push_back(T * p);
    }
  }
  RigidRansacParams params;
  params.inlier_threshold = 0.01;
  const RigidRansacResult r = ransac_rigid(from, to, params);
  ASSERT_TRUE(r.ok);
  EXPECT_LT((r.to_from_from.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(r.inliers.size(), 70u);
  for (int i : r.inliers) EXPECT_GE(i % 10, 3) << i;
  EXPECT_LT(r.rms, 1e-9);
  EXPECT_TRUE(r.covariance.allFinite());
  EXPECT_GT(r.covariance.diagonal().minCoeff(), 0);
}

TEST(RigidRansac, FailsOnTooFewOrCollinearPoints) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 20; ++i) line.push_back(Eigen::Vector3d(0.1 * i, 0, 1));
  EXPECT_FALSE(ransac_rigid(line, line, {}).ok);
  const std::vector<Eigen::Vector3d> two{{0, 0, 1}, {1, 0, 1}};
  EXPECT_FALSE(ransac_rigid(two, two, {}).ok);
}

TEST(VisualOdometry, FollowsAKnownMotionThroughATexturedRoom) {
  const SyntheticRun r = run_synthetic(20, walk);
  // 20 frames: 0.39 m and 9.5° of motion
  EXPECT_LT(r.max_translation_error, 0.01);
  EXPECT_LT(r.max_rotation_error, 0.3 * M_PI / 180);
  EXPECT_EQ(r.failures, 0);
}

// The dense refinement alone (seed 002, IV's estimate refined as Kerl et al. 2013): two rendered
// views 2 cm and 1° apart; from a start 1.5 cm and 0.8° off it lands within 1 mm and 0.05° of
// the true motion, and a start beyond max_translation_change from its result is refused.
TEST(DenseAlignment, RecoversAKnownMotionFromAPerturbedStart) {
  TexturedRoom room;
  const Eigen::Isometry3d key_pose = walk(3);
  Eigen::Isometry3d current_pose = key_pose;
  current_pose.translate(Eigen::Vector3d(0.01, -0.005, 0.015));
  current_pose.rotate(Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
  const auto frame = [&](const Eigen::Isometry3d& pose, const DenseAlignmentParams& p) {
    ColorImage color;
    DepthImage depth;
    room.render(pose, kVga, 640, 480, color, depth);
    cv::Mat gray;
    cv::cvtColor(color.image, gray, cv::COLOR_BGR2GRAY);
    return DenseFrame(gray, plexus::depth_in_metres(depth), kVga, p);
  };
  const DenseAlignmentParams params;
  ASSERT_GT(params.levels, 0);
  const DenseFrame key = frame(key_pose, params), now = frame(current_pose, params);
  const Eigen::Isometry3d truth = key_pose.inverse() * current_pose;
  Eigen::Isometry3d start = truth;
  start.translate(Eigen::Vector3d(0.01, 0.008, -0.008));
  start.rotate(Eigen::AngleAxisd(0.8 * M_PI / 180, Eigen::Vector3d(1, -0.5, 0.4).normalized()));
  const Eigen::Matrix<double, 6, 6> loose = Eigen::Matrix<double, 6, 6>::Identity();  // weak prior
  const DenseResult r = align_dense(key, now, start, loose, params);
  ASSERT_TRUE(r.ok);
  const Eigen::Isometry3d e = truth.inverse() * r.key_from_current;
  std::cout << "dense: error " << e.translation().norm() * 1000 << " mm, "
            << angle_of(e.linear()) * 180 / M_PI << " deg, " << r.points << " residuals\n";
  EXPECT_LT(e.translation().norm(), 0.001);
  EXPECT_LT(angle_of(e.linear()), 0.05 * M_PI / 180);
  DenseAlignmentParams tight = params;
  tight.max_translation_change = 0.005;  // the result is ~1.5 cm from this start
  EXPECT_FALSE(align_dense(key, now, start, loose, tight).ok);
}

TEST(VisualOdometry, StartsNewKeyframesWhenTracksThinOut) {
  // a pan of 3° per frame: after 25 frames (72°) the first view is gone
  const auto pan = [](int i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(3.0 * M_PI / 180 * i, Eigen::Vector3d::UnitY())
                     .toRotationMatrix();
    return T;
  };
  const SyntheticRun r = run_synthetic(25, pan);
  EXPECT_GE(r.keyframes, 3);
  EXPECT_EQ(r.failures, 0);
  EXPECT_LT(r.max_rotation_error, 1.0 * M_PI / 180);
  EXPECT_LT(r.max_translation_error, 0.03);
  EXPECT_NEAR(angle_of(r.last.linear()), 72 * M_PI / 180, 1.0 * M_PI / 180);
}

TEST(VisualOdometry, StartsAtTheInitialPose) {
  StageHarness vo("visual_odometry", "{initial_pose: [1, 2, 3, 0, 0, 0.7071067811865476, "
                                     "0.7071067811865476]}");
  TexturedRoom room;
  ColorImage color;
  DepthImage depth;
  room.render(Eigen::Isometry3d::Identity(), kVga, 640, 480, color, depth);
  vo.set_input("color", color);
  vo.set_input("depth", depth);
  vo.run();
  const auto pose = vo.output<Pose>("pose");
  EXPECT_TRUE(pose->world_from_sensor.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(Eigen::AngleAxisd(pose->world_from_sensor.linear()).angle(), M_PI / 2, 1e-9);
}

TEST(VisualOdometry, AFrameWithoutDepthKeepsTheLastPoseAndCountsAFailure) {
  TexturedRoom room;
  StageHarness vo("visual_odometry", "{failures_reported_after: 2}");
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    ColorImage color;
    DepthImage depth;
    room.render(walk(i), kVga, 640, 480, color, depth);
    if (i >= 2 && i <= 4) depth.depth.setTo(0);  // three frames with no return
    vo.set_input("color", color);
    vo.set_input("depth", depth);
    vo.run();
    const Eigen::Isometry3d pose = vo.output<Pose>("pose")->world_from_sensor;
    if (i >= 2 && i <= 4) {
      EXPECT_TRUE(pose.isApprox(last)) << i;
    } else {
      EXPECT_LT((walk(i).inverse() * pose).translation().norm(), 0.005) << i;
    }
    last = pose;
  }
  const auto& counters = vo.results().counters();
  EXPECT_EQ(counters.at("failures"), 3);
  EXPECT_EQ(counters.at("failure_runs"), 1);
  EXPECT_EQ(std::get<double>(vo.results().summaries().at("longest_failure_run")), 3.0);
}

// seed 002's Hubo carries its cameras on the head: with `mount` the output is the body's pose,
// odom_from_body = odom_from_camera · mount⁻¹, and initial_pose is the body's.
TEST(VisualOdometry, WithAMountReportsTheBodysPoseAndMovesItsCovariance) {
  const std::string mount = "[0.1, 0.05, 1.2, 2, 20, 5]";
  const Eigen::Isometry3d body_from_camera = plexus::camera_mount({0.1, 0.05, 1.2}, {2, 20, 5});
  // the body starts at (1, 2, 0) yawed 30°, then walks 2 cm forward and turns 0.5° per frame
  const Eigen::Isometry3d initial_body(Eigen::Translation3d(1, 2, 0) *
                                       Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()));
  const auto body = [&](int i) {
    return Eigen::Isometry3d(initial_body * Eigen::Translation3d(0.02 * i, 0, 0) *
                             Eigen::AngleAxisd(0.5 * M_PI / 180 * i, Eigen::Vector3d::UnitZ()));
  };
  // the room is placed so that the first camera pose is its origin
  const Eigen::Isometry3d room_from_odom = (initial_body * body_from_camera).inverse();
  const Eigen::Isometry3d initial_camera = initial_body * body_from_camera;
  const auto pose_param = [](const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    std::ostringstream s;
    s.precision(17);
    s << "[" << T.translation().x() << ", " << T.translation().y() << ", " << T.translation().z()
      << ", " << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]";
    return s.str();
  };
  StageHarness mounted("visual_odometry",
                       "{mount: " + mount + ", initial_pose: " + pose_param(initial_body) + "}");
  StageHarness camera("visual_odometry", "{initial_pose: " + pose_param(initial_camera) + "}");
  TexturedRoom room;
  for (int i = 0; i < 12; ++i) {
    ColorImage color;
    DepthImage depth;
    room.render(room_from_odom * body(i) * body_from_camera, kVga, 640, 480, color, depth);
    for (StageHarness* h : {&mounted, &camera}) {
      h->set_input("color", color);
      h->set_input("depth", depth);
      h->run();
    }
    const auto b = mounted.output<Pose>("pose");
    const auto c = camera.output<Pose>("pose");
    EXPECT_EQ(b->sensor_frame_id, "base");
    EXPECT_EQ(c->sensor_frame_id, "camera");
    const Eigen::Isometry3d error = body(i).inverse() * b->world_from_sensor;
    EXPECT_LT(error.translation().norm(), 0.005) << i;
    EXPECT_LT(angle_of(error.linear()), 0.2 * M_PI / 180) << i;
    EXPECT_TRUE(b->world_from_sensor.isApprox(c->world_from_sensor * body_from_camera.inverse(),
                                              1e-9));
    if (i == 0) continue;
    // p_body = p_camera − R_camera·m: a rotation δω of the camera moves the body by
    // δω × (p_camera − p_body), so Σ_body = J Σ_camera Jᵀ, J = [I, [p_camera − p_body]×; 0, I]
    const Eigen::Vector3d a = c->world_from_sensor.translation() - b->world_from_sensor.translation();
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
    J.topRightCorner<3, 3>() << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    const Eigen::Matrix<double, 6, 6> expected = J * c->covariance * J.transpose();
    EXPECT_TRUE(b->covariance.isApprox(expected, 1e-6)) << i;
    const Eigen::Matrix3d body_rotation = b->covariance.bottomRightCorner<3, 3>();
    const Eigen::Matrix3d camera_rotation = c->covariance.bottomRightCorner<3, 3>();
    EXPECT_TRUE(body_rotation.isApprox(camera_rotation, 1e-9));
    // over a 1.2 m lever arm the position's covariance does change (here it shrinks by a fifth:
    // the camera's translation and rotation errors are correlated)
    const double body_position = b->covariance.topLeftCorner<3, 3>().trace();
    const double camera_position = c->covariance.topLeftCorner<3, 3>().trace();
    EXPECT_GT(std::abs(body_position - camera_position), 0.05 * camera_position) << i;
  }
  EXPECT_NE(plexus::testing::params_error("visual_odometry", "{mount: [0, 0, 1]}"), "");
  EXPECT_NE(plexus::testing::params_error("visual_odometry", "{mount: " + mount +
                                                                 ", body_frame: ''}")
                .find("body_frame"), std::string::npos);
}

TEST(VisualOdometry, TheClassNamesBothSizesOfAnImageAndADepthThatDiffer) {
  VisualOdometry vo{VisualOdometryParams{}};
  const cv::Mat gray(480, 640, CV_8UC1, cv::Scalar(0)), depth(240, 320, CV_32FC1, cv::Scalar(1));
  try {
    vo.process(gray, depth, kVga);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("640x480"), std::string::npos) << what;
    EXPECT_NE(what.find("320x240"), std::string::npos) << what;
  }
}

std::string run_error(const ColorImage& color, const DepthImage& depth) {
  StageHarness vo("visual_odometry");
  vo.set_input("color", color);
  vo.set_input("depth", depth);
  try {
    vo.run();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(VisualOdometry, RefusesADepthNotRegisteredToTheColour) {
  TexturedRoom room;
  ColorImage color;
  DepthImage depth;
  room.render(Eigen::Isometry3d::Identity(), kVga, 640, 480, color, depth);
  DepthImage small = depth;
  cv::resize(depth.depth, small.depth, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  const std::string size = run_error(color, small);
  EXPECT_NE(size.find("is not registered to the colour image"), std::string::npos) << size;
  EXPECT_NE(size.find("320x240"), std::string::npos) << size;
  EXPECT_NE(size.find("640x480"), std::string::npos) << size;
  DepthImage other = depth;
  other.intrinsics.fx = 570;
  const std::string intrinsics = run_error(color, other);
  EXPECT_NE(intrinsics.find("is not registered"), std::string::npos) << intrinsics;
  EXPECT_EQ(run_error(color, depth), "");
}

TEST(VisualOdometry, RefusesContradictoryParameters) {
  EXPECT_NE(plexus::testing::params_error("visual_odometry", "{max_features: 100}")
                .find("refill_below"), std::string::npos);
  EXPECT_NE(plexus::testing::params_error("visual_odometry", "{min_depth: 3, max_depth: 2}")
                .find("max_depth"), std::string::npos);
  EXPECT_EQ(plexus::testing::params_error("visual_odometry", "{}"), "");
}

Pose pose_at(double x, double yaw, double stamp) {
  Pose p;
  p.frame_id = "odom";
  p.sensor_frame_id = "camera";
  p.stamp = stamp;
  p.world_from_sensor = Eigen::Translation3d(x, 0, 0) *
                        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return p;
}

TEST(NoMovement, FiresOnlyAfterNStillFrames) {
  StageHarness still("no_movement", "{frames: 5, translation: 0.01, rotation: 0.01}");
  std::vector<bool> decisions;
  std::vector<Pose> poses;
  for (int i = 0; i < 3; ++i) poses.push_back(pose_at(0.04 * i, 0, i));       // walking
  for (int i = 0; i < 8; ++i) poses.push_back(pose_at(0.1 + 0.001 * (i % 2), 0.002, 3 + i));
  poses.push_back(pose_at(0.1, 0.05, 11));                                     // a turn
  for (const Pose& p : poses) {
    still.set_input("pose", p);
    still.run();
    decisions.push_back(still.output<NoMovement>("no_movement")->still);
  }
  // still poses are 3..10: the window of 5 holds only them from frame 7 on
  const std::vector<bool> expected{false, false, false, false, false, false, false,
                                   true,  true,  true,  true,  false};
  EXPECT_EQ(decisions, expected);
  EXPECT_EQ(still.results().counters().at("no_movement_frames"), 4);
  EXPECT_EQ(still.results().counters().at("stops"), 1);
}

TEST(NoMovement, NeedsAFullWindow) {
  NoMovementDetector d(3, 0.01, 0.01);
  EXPECT_FALSE(d.update(pose_at(0, 0, 0)).still);
  EXPECT_FALSE(d.update(pose_at(0, 0, 1)).still);
  const NoMovement m = d.update(pose_at(0, 0, 2));
  EXPECT_TRUE(m.still);
  EXPECT_EQ(m.still_frames, 1);
  EXPECT_EQ(m.seen, 3);
}

// TUM ground truth: stamp → world_from_camera, interpolated linearly / by slerp.
struct GroundTruth {
  std::map<double, Eigen::Isometry3d> poses;
  Eigen::Isometry3d at(double t) const {
    auto hi = poses.lower_bound(t);
    if (hi == poses.begin()) return hi->second;
    auto lo = std::prev(hi);
    if (hi == poses.end()) return lo->second;
    const double a = (t - lo->first) / (hi->first - lo->first);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = (1 - a) * lo->second.translation() + a * hi->second.translation();
    T.linear() = Eigen::Quaterniond(lo->second.linear())
                     .slerp(a, Eigen::Quaterniond(hi->second.linear()))
                     .toRotationMatrix();
    return T;
  }
};

TEST(VisualOdometry, TumFr1RpyStaysCloseToTheGroundTruth) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "tum_fr1_rpy");
  GroundTruth gt;
  {
    std::ifstream in(dir / "groundtruth.txt");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream s(line);
      double t, x, y, z, qx, qy, qz, qw;
      s >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
      gt.poses[t] = Eigen::Translation3d(x, y, z) * Eigen::Quaterniond(qw, qx, qy, qz);
    }
  }
  std::ifstream assoc(dir / "associations.txt");
  std::string line;
  const PinholeIntrinsics fr1{517.3, 516.5, 318.6, 255.3};
  StageHarness vo("visual_odometry");
  Eigen::Isometry3d first_gt = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d previous_gt, previous_est;
  double sq_t = 0, sq_r = 0, sq_rel_t = 0, sq_rel_r = 0, max_t = 0, max_r = 0;
  int n = 0;
  double last_stamp = 0;
  while (std::getline(assoc, line)) {
    std::istringstream s(line);
    double rgb_t, depth_t;
    std::string rgb_file, depth_file;
    if (!(s >> rgb_t >> rgb_file >> depth_t >> depth_file)) continue;
    ColorImage color;
    color.image = cv::imread((dir / rgb_file).string(), cv::IMREAD_COLOR);
    color.intrinsics = fr1;
    color.stamp = rgb_t;
    DepthImage depth;
    depth.depth = cv::imread((dir / depth_file).string(), cv::IMREAD_UNCHANGED);
    depth.depth_scale = 5000;
    depth.intrinsics = fr1;
    depth.stamp = depth_t;
    ASSERT_FALSE(color.image.empty() || depth.depth.empty()) << rgb_file;
    vo.set_input("color", color);
    vo.set_input("depth", depth);
    vo.run();
    const Eigen::Isometry3d est = vo.output<Pose>("pose")->world_from_sensor;
    const Eigen::Isometry3d truth_world = gt.at(rgb_t);
    if (n == 0) first_gt = truth_world;
    const Eigen::Isometry3d truth = first_gt.inverse() * truth_world;
    const Eigen::Isometry3d e = truth.inverse() * est;
    sq_t += e.translation().squaredNorm();
    sq_r += std::pow(angle_of(e.linear()), 2);
    max_t = std::max(max_t, e.translation().norm());
    max_r = std::max(max_r, angle_of(e.linear()));
    if (n > 0) {
      const Eigen::Isometry3d rel =
          (previous_gt.inverse() * truth).inverse() * (previous_est.inverse() * est);
      sq_rel_t += rel.translation().squaredNorm();
      sq_rel_r += std::pow(angle_of(rel.linear()), 2);
    }
    last_stamp = rgb_t;
    previous_gt = truth;
    previous_est = est;
    ++n;
  }
  ASSERT_EQ(n, 40);
  const double rmse_t = std::sqrt(sq_t / n), rmse_r = std::sqrt(sq_r / n) * 180 / M_PI;
  const double rpe_t = std::sqrt(sq_rel_t / (n - 1));
  const double rpe_r = std::sqrt(sq_rel_r / (n - 1)) * 180 / M_PI;
  const Eigen::Isometry3d total = first_gt.inverse() * gt.at(last_stamp);
  std::cout << "tum_fr1_rpy, " << n << " frames, ground-truth motion "
            << total.translation().norm() << " m, " << angle_of(total.linear()) * 180 / M_PI
            << " deg\n  aligned at the first frame: RMSE " << rmse_t << " m, " << rmse_r
            << " deg; max " << max_t << " m, " << max_r * 180 / M_PI
            << " deg\n  frame to frame: RMSE " << rpe_t << " m, " << rpe_r << " deg\n  keyframes "
            << vo.results().counters().at("keyframes") << ", failures "
            << (vo.results().counters().count("failures") ? vo.results().counters().at("failures")
                                                          : 0)
            << ", inliers mean " << vo.results().series().at("inliers").mean() << "\n";
  // measured: 0.014 m, 1.7 deg aligned; 0.0058 m, 0.29 deg frame to frame
  EXPECT_LT(rmse_t, 0.05);
  EXPECT_LT(rmse_r, 4.0);
  EXPECT_LT(rpe_t, 0.02);
  EXPECT_LT(rpe_r, 1.0);
}

}  // namespace
}  // namespace plexus::trackers
