// forward_kinematics_bench.cpp — one frame of Baxter's skeleton (two 7-row arms and the
// 3-row torso, m = 5), as the stage computes it per frame.
//
//   build/bench/forward_kinematics_bench
#include <benchmark/benchmark.h>

#include "forward_kinematics.hpp"

namespace plexus::filters {
namespace {

constexpr double kHalfPi = 1.5707963267948966;

FkChain baxter_arm(const std::string& side, double y, double yaw) {
  FkChain chain;
  chain.dh.name = side;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translate(Eigen::Vector3d(0.024645, y, 0.118588));
  mount.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  mount.translate(Eigen::Vector3d(0.055695, 0, 0.011038));
  chain.dh.base_from_chain = mount;
  chain.dh.rows = {{0.27035, 0.069, -kHalfPi, 0},  {0, 0, kHalfPi, kHalfPi},
                   {0.36435, 0.069, -kHalfPi, 0},  {0, 0, kHalfPi, 0},
                   {0.37429, 0.010, -kHalfPi, 0},  {0, 0, kHalfPi, 0},
                   {0.229525, 0, 0, 0}};
  for (const char* j : {"s0", "s1", "e0", "e1", "w0", "w1", "w2"})
    chain.dh.joints.push_back(side + "_" + j);
  return chain;
}

void BM_BaxterSkeleton(benchmark::State& state) {
  ForwardKinematicsConfig config;
  config.chains = {baxter_arm("left", 0.219645, 0.7854), baxter_arm("right", -0.219645, -0.7854)};
  FkChain torso;
  torso.dh.name = "torso";
  torso.movable = false;
  torso.dh.base_from_chain.translate(Eigen::Vector3d(0, 0, -0.924));
  torso.dh.rows = {{0.862, 0, 0, 0}, {0.748, 0, 0, 0}, {0.064, 0.04, 0, 0}};
  torso.dh.joints = {"", "", ""};
  config.chains.push_back(torso);
  config.camera_from_robot.translate(Eigen::Vector3d(0.1, -0.3, 2.0));
  config.camera_from_robot.rotate(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, -1, 0.2).normalized()));
  ForwardKinematics fk(config);
  JointState joints;
  for (const char* side : {"left_", "right_"})
    for (const char* j : {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}) {
      joints.names.push_back(std::string(side) + j);
      joints.positions.push_back(0.1 * double(joints.names.size()));
    }
  for (auto _ : state) {
    Skeleton skeleton;  // a fresh output per frame, as the stage publishes one
    fk.compute(joints, skeleton);
    benchmark::DoNotOptimize(skeleton);
  }
}
BENCHMARK(BM_BaxterSkeleton)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::filters

BENCHMARK_MAIN();
