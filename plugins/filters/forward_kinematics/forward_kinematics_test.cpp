// Tests of forward_kinematics: Baxter's DH chains (the README's block) against the URDF's own
// forward kinematics; T's direction and its fit to calibration pairs; eq. 5's points; the
// located errors of the nested parameters.
#include "forward_kinematics.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "plexus/testing/gtest.hpp"
#include "plexus/testing/stage_harness.hpp"

namespace plexus::filters {
namespace {

using plexus::testing::params_error;
using plexus::testing::StageHarness;

constexpr double kPi = 3.14159265358979323846;

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The YAML block between the README's baxter-chains markers, its common indentation removed.
std::string readme_chains() {
  const std::string text =
      read_text(std::filesystem::path(PLEXUS_TEST_SOURCE_DIR) /
                "plugins/filters/forward_kinematics/README.md");
  const std::string begin = "<!-- baxter-chains:begin -->\n```yaml\n";
  const std::string end = "```\n<!-- baxter-chains:end -->";
  const auto b = text.find(begin);
  const auto e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return "";
  std::stringstream block(text.substr(b + begin.size(), e - b - begin.size()));
  std::string out, line;
  while (std::getline(block, line)) out += (line.size() >= 6 ? line.substr(6) : line) + "\n";
  return out;
}

// ---- A minimal URDF reading: joints' origin, axis, parent and child (no tinyxml2 headers here).

struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

std::string attribute(const std::string& element, const std::string& name) {
  std::smatch m;
  if (std::regex_search(element, m, std::regex("\\b" + name + "=\"([^\"]*)\"")))
    return m[1];
  return "";
}

Eigen::Vector3d three(const std::string& text) {
  std::stringstream s(text);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  s >> v.x() >> v.y() >> v.z();
  return v;
}

// The first element `<tag .../>` inside `block`, or "".
std::string element(const std::string& block, const std::string& tag) {
  const auto at = block.find("<" + tag + " ");
  if (at == std::string::npos) return "";
  return block.substr(at, block.find('>', at) - at);
}

std::map<std::string, UrdfJoint> read_urdf_joints(const std::filesystem::path& file) {
  const std::string text = read_text(file);
  std::map<std::string, UrdfJoint> by_child;
  for (auto at = text.find("<joint "); at != std::string::npos; at = text.find("<joint ", at + 1)) {
    const std::string block = text.substr(at, text.find("</joint>", at) - at);
    UrdfJoint j;
    const std::string head = block.substr(0, block.find('>'));
    j.name = attribute(head, "name");
    j.type = attribute(head, "type");
    j.parent = attribute(element(block, "parent"), "link");
    j.child = attribute(element(block, "child"), "link");
    if (j.type.empty() || j.child.empty() || j.parent.empty()) continue;  // a transmission's
    const std::string origin = element(block, "origin");
    const Eigen::Vector3d xyz = three(attribute(origin, "xyz"));
    const Eigen::Vector3d rpy = three(attribute(origin, "rpy"));
    j.origin.translate(xyz);
    j.origin.rotate(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
    if (!element(block, "axis").empty()) j.axis = three(attribute(element(block, "axis"), "xyz"));
    by_child[j.child] = j;
  }
  return by_child;
}

// URDF forward kinematics: the pose of `link` in the base frame at joint positions `q`.
Eigen::Isometry3d urdf_pose(const std::map<std::string, UrdfJoint>& joints, const std::string& link,
                            const std::map<std::string, double>& q) {
  auto it = joints.find(link);
  if (it == joints.end()) return Eigen::Isometry3d::Identity();  // the root, "base"
  const UrdfJoint& j = it->second;
  Eigen::Isometry3d pose = urdf_pose(joints, j.parent, q) * j.origin;
  if (j.type == "revolute" || j.type == "continuous") {
    auto angle = q.find(j.name);
    pose.rotate(Eigen::AngleAxisd(angle == q.end() ? 0.0 : angle->second, j.axis.normalized()));
  }
  return pose;
}

// Where a joint's origin is in the base frame (its rotation does not move it).
Eigen::Vector3d urdf_joint_origin(const std::map<std::string, UrdfJoint>& joints,
                                  const std::string& joint, const std::map<std::string, double>& q) {
  for (const auto& [child, j] : joints)
    if (j.name == joint) return (urdf_pose(joints, j.parent, q) * j.origin).translation();
  ADD_FAILURE() << "no URDF joint " << joint;
  return Eigen::Vector3d::Zero();
}

const std::vector<std::vector<double>> kJointVectors = {
    {0, 0, 0, 0, 0, 0, 0},
    {0.3, -0.5, 0.8, 1.2, -0.7, 0.9, 0.4},
    {-1.0, 0.6, -2.0, 2.0, 2.5, -1.2, -2.8},
    {1.5, -1.9, 3.0, 0.1, -3.0, 1.9, 3.0},
    {-0.4, 0.9, 0.2, 2.4, 1.1, -1.5, -0.6},
};
const char* kArmJoints[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};

JointState baxter_state(const std::vector<double>& left, const std::vector<double>& right) {
  JointState s;
  s.stamp = 2.5;
  for (int i = 0; i < 7; ++i) {
    s.names.push_back(std::string("left_") + kArmJoints[i]);
    s.positions.push_back(left[std::size_t(i)]);
    s.names.push_back(std::string("right_") + kArmJoints[i]);
    s.positions.push_back(right[std::size_t(i)]);
  }
  s.names.push_back("head_pan");
  s.positions.push_back(0.2);
  return s;
}

std::map<std::string, double> as_map(const JointState& s) {
  std::map<std::string, double> q;
  for (std::size_t i = 0; i < s.names.size(); ++i) q[s.names[i]] = s.positions[i];
  return q;
}

// An asymmetric T: a rotation about a skew axis and an offset, camera <- robot.
Eigen::Isometry3d asymmetric_t() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.3, -0.2, 1.9));
  t.rotate(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.2, -0.9, 0.4).normalized()));
  return t;
}

std::string matrix_yaml(const Eigen::Isometry3d& t) {
  std::ostringstream y;
  y.precision(17);
  y << "{matrix: [";
  for (int r = 0; r < 4; ++r) {
    y << (r ? ", [" : "[");
    for (int c = 0; c < 4; ++c) y << (c ? ", " : "") << t.matrix()(r, c);
    y << "]";
  }
  y << "]}";
  return y.str();
}

void expect_near(const Eigen::Vector3f& got, const Eigen::Vector3d& want, double tol,
                 const std::string& what) {
  EXPECT_LT((got.cast<double>() - want).norm(), tol)
      << what << ": got " << got.transpose() << ", want " << want.transpose();
}

// (1) Baxter's DH table, as the README gives it to the pipeline, against the URDF.
TEST(ForwardKinematicsBaxter, TheReadmeChainsAgreeWithTheUrdfWithin1mm) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "baxter_description");
  const auto urdf = read_urdf_joints(data / "urdf" / "baxter.urdf");
  ASSERT_GT(urdf.size(), 20u);
  const std::string chains = readme_chains();
  ASSERT_FALSE(chains.empty()) << "the README's baxter-chains block is missing";
  const Eigen::Isometry3d t = asymmetric_t();
  StageHarness fk("forward_kinematics",
                  chains + "camera_from_robot: " + matrix_yaml(t) + "\npoints_per_link: 4\n");

  for (std::size_t v = 0; v < kJointVectors.size(); ++v) {
    const std::vector<double>& left = kJointVectors[v];
    const std::vector<double>& right = kJointVectors[(v + 2) % kJointVectors.size()];
    const JointState state = baxter_state(left, right);
    const auto q = as_map(state);
    fk.set_input("joints", state);
    fk.run();
    const auto skeleton = fk.output<Skeleton>("skeleton");
    ASSERT_EQ(skeleton->chains.size(), 3u);
    EXPECT_EQ(skeleton->frame_id, "camera");
    EXPECT_EQ(skeleton->stamp, 2.5);
    for (const std::string side : {"left", "right"}) {
      const SkeletonChain* arm = skeleton->chain(side);
      ASSERT_NE(arm, nullptr);
      ASSERT_EQ(arm->joints.size(), 8u) << side;
      const std::string what = side + " arm, joint vector " + std::to_string(v);
      auto joint = [&](const char* j) { return urdf_joint_origin(urdf, side + "_" + j, q); };
      auto in_link = [&](const char* link, double z) {
        return (urdf_pose(urdf, side + "_" + link, q) * Eigen::Vector3d(0, 0, z)).eval();
      };
      // The DH origins that are URDF joint positions, and the d-corners on the URDF's axes.
      const std::vector<std::pair<std::size_t, Eigen::Vector3d>> vertices = {
          {0, joint("s0")},
          {1, in_link("upper_shoulder", 0.27035)},
          {2, joint("s1")},
          {3, in_link("upper_elbow", 0.26242)},
          {4, joint("e1")},
          {5, in_link("upper_forearm", 0.2707)},
          {6, joint("w1")},
          {7, urdf_joint_origin(urdf, side + "_hand", q)},
      };
      for (const auto& [i, robot] : vertices)
        expect_near(arm->joints[i], t * robot, 1e-3, what + ", vertex " + std::to_string(i));
      // E0, W0, W2 are no DH origins: they lie on links 2, 4, 6 at their URDF offsets.
      const std::vector<std::tuple<const char*, std::size_t, double>> on_links = {
          {"e0", 2, 0.102}, {"w0", 4, 0.10359}, {"w2", 6, 0.115975}};
      for (const auto& [j, link, offset] : on_links) {
        const Eigen::Vector3f from = arm->joints[link], to = arm->joints[link + 1];
        const Eigen::Vector3f at = from + float(offset) * (to - from).normalized();
        expect_near(at, t * joint(j), 1e-3, what + ", joint " + j);
      }
      expect_near(arm->end_effector, t * urdf_joint_origin(urdf, side + "_hand", q), 1e-3,
                  what + ", end effector");
      for (std::size_t l = 0; l < arm->links(); ++l) EXPECT_TRUE(arm->movable(l)) << what;
    }
    const SkeletonChain* torso = skeleton->chain("torso");
    ASSERT_NE(torso, nullptr);
    ASSERT_EQ(torso->joints.size(), 5u);
    for (std::size_t l = 0; l < torso->links(); ++l) EXPECT_FALSE(torso->movable(l));
    expect_near(torso->joints[2], t * Eigen::Vector3d(0, 0, 0.686), 1e-6, "torso at head_pan");
    EXPECT_NEAR(urdf_joint_origin(urdf, "head_pan", q).z(), 0.686, 1e-9);
  }
}

// ---- (2) The stage: T's direction, calibration, errors.

// One chain: a 1 m link along the robot's x, turned by joint `j` about z.
const char* kOneLink =
    "chains:\n"
    "  - name: arm\n"
    "    rows:\n"
    "      - {d: 0, a: 1, alpha: 0, theta_offset: 0}\n"
    "    joints: [j]\n";

JointState one_joint(double q) {
  JointState s;
  s.names = {"j"};
  s.positions = {q};
  return s;
}

std::shared_ptr<const Skeleton> run_once(const std::string& params, const JointState& state) {
  StageHarness fk("forward_kinematics", params);
  fk.set_input("joints", state);
  fk.run();
  return fk.output<Skeleton>("skeleton");
}

TEST(ForwardKinematicsStage, TMapsRobotPointsIntoTheCameraFrame) {
  // T: 90° about z, then 0.5 m along x. The link's end (1, 0, 0) lands at (0.5, 1, 0); the
  // inverse would put it at (0, -0.5, 0).
  const auto s = run_once(std::string(kOneLink) +
                              "camera_from_robot: {xyz: [0.5, 0, 0], rpy: [0, 0, 1.5707963267948966]}\n"
                              "frame: kinect\n",
                          one_joint(0.0));
  ASSERT_EQ(s->chains.size(), 1u);
  EXPECT_EQ(s->frame_id, "kinect");
  const SkeletonChain& arm = s->chains[0];
  ASSERT_EQ(arm.joints.size(), 2u);
  expect_near(arm.joints[0], {0.5, 0, 0}, 1e-6, "base");
  expect_near(arm.joints[1], {0.5, 1, 0}, 1e-6, "end");
  expect_near(arm.end_effector, {0.5, 1, 0}, 1e-6, "end effector");
  // The joint turns the link: at q = 90° the end is at robot (0, 1, 0) -> camera (-0.5, 0, 0).
  const auto turned = run_once(std::string(kOneLink) +
                                   "camera_from_robot: {xyz: [0.5, 0, 0], rpy: [0, 0, 1.5707963267948966]}\n",
                               one_joint(kPi / 2));
  expect_near(turned->chains[0].joints[1], {-0.5, 0, 0}, 1e-6, "turned end");
  EXPECT_EQ(turned->frame_id, "camera");
}

TEST(ForwardKinematicsStage, AMatrixAndItsXyzRpyAgree) {
  const Eigen::Isometry3d t = asymmetric_t();
  const Eigen::Vector3d rpy = t.rotation().eulerAngles(2, 1, 0).reverse();
  std::ostringstream xyzrpy;
  xyzrpy.precision(17);
  xyzrpy << "camera_from_robot: {xyz: [" << t.translation().x() << ", " << t.translation().y()
         << ", " << t.translation().z() << "], rpy: [" << rpy.x() << ", " << rpy.y() << ", "
         << rpy.z() << "]}\n";
  const auto a = run_once(std::string(kOneLink) + "camera_from_robot: " + matrix_yaml(t) + "\n",
                          one_joint(0.7));
  const auto b = run_once(std::string(kOneLink) + xyzrpy.str(), one_joint(0.7));
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_LT((a->chains[0].joints[i] - b->chains[0].joints[i]).norm(), 1e-6);
  expect_near(a->chains[0].joints[1], t * Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0), 1e-6,
              "end");
}

TEST(ForwardKinematicsStage, CalibrationPairsGiveTheMatrixSkeletonAndAZeroRms) {
  const Eigen::Isometry3d t = asymmetric_t();
  const std::vector<Eigen::Vector3d> robot = {
      {0.8, 0.3, 0.1}, {0.8, -0.3, 0.1}, {0.6, 0.0, 0.4}, {0.5, 0.2, -0.2}};
  std::ostringstream pairs;
  pairs.precision(17);
  pairs << "calibration_pairs:\n";
  for (const auto& r : robot) {
    const Eigen::Vector3d c = t * r;
    pairs << "  - {robot: [" << r.x() << ", " << r.y() << ", " << r.z() << "], camera: ["
          << c.x() << ", " << c.y() << ", " << c.z() << "]}\n";
  }
  const std::string chains = readme_chains();
  ASSERT_FALSE(chains.empty());
  const JointState state = baxter_state(kJointVectors[1], kJointVectors[3]);

  StageHarness fitted("forward_kinematics", chains + pairs.str());
  fitted.set_input("joints", state);
  fitted.run();
  const auto a = fitted.output<Skeleton>("skeleton");
  const auto b = run_once(chains + "camera_from_robot: " + matrix_yaml(t) + "\n", state);
  ASSERT_EQ(a->chains.size(), b->chains.size());
  for (std::size_t c = 0; c < a->chains.size(); ++c) {
    ASSERT_EQ(a->chains[c].points.size(), b->chains[c].points.size());
    for (std::size_t k = 0; k < a->chains[c].points.size(); ++k)
      EXPECT_LT((a->chains[c].points[k] - b->chains[c].points[k]).norm(), 1e-5);
  }
  const auto& summaries = fitted.results().summaries();
  ASSERT_EQ(summaries.count("calibration_rms"), 1u);
  EXPECT_LT(std::get<double>(summaries.at("calibration_rms")), 1e-9);
}

TEST(ForwardKinematicsStage, ADegenerateOrInconsistentCalibrationIsRefused) {
  const std::string collinear = params_error(
      "forward_kinematics", std::string(kOneLink) +
                                "calibration_pairs:\n"
                                "  - {robot: [0, 0, 0], camera: [1, 0, 0]}\n"
                                "  - {robot: [1, 0, 0], camera: [2, 0, 0]}\n"
                                "  - {robot: [2, 0, 0], camera: [3, 0, 0]}\n");
  EXPECT_NE(collinear.find("parameter 'calibration_pairs'"), std::string::npos) << collinear;
  EXPECT_NE(collinear.find("the robot-frame points are collinear"), std::string::npos)
      << collinear;
  const std::string two = params_error("forward_kinematics",
                                       std::string(kOneLink) +
                                           "calibration_pairs:\n"
                                           "  - {robot: [0, 0, 0], camera: [1, 0, 0]}\n"
                                           "  - {robot: [1, 0, 0], camera: [2, 0, 0]}\n");
  EXPECT_NE(two.find("at least 3 point pairs, got 2"), std::string::npos) << two;
  // Pairs out of order: no rigid motion maps one set onto the other.
  const std::string shuffled = params_error(
      "forward_kinematics", std::string(kOneLink) +
                                "calibration_pairs:\n"
                                "  - {robot: [0, 0, 0], camera: [0, 0, 0]}\n"
                                "  - {robot: [1, 0, 0], camera: [0, 0, 1]}\n"
                                "  - {robot: [0, 1, 0], camera: [1, 0, 0]}\n"
                                "  - {robot: [0, 0, 1], camera: [0, 2, 0]}\n");
  EXPECT_NE(shuffled.find("above calibration_max_rms"), std::string::npos) << shuffled;
  const std::string neither = params_error("forward_kinematics", kOneLink);
  EXPECT_NE(neither.find("parameter 'camera_from_robot' (not set): the robot -> camera transform"),
            std::string::npos) << neither;
  const std::string both = params_error(
      "forward_kinematics", std::string(kOneLink) +
                                "camera_from_robot: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
                                "calibration_pairs: []\n");
  EXPECT_NE(both.find("either as camera_from_robot or as calibration_pairs, not both"),
            std::string::npos) << both;
}

const char* kT = "camera_from_robot: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n";

TEST(ForwardKinematicsStage, RowProblemsAreLocatedInsideTheChains) {
  const std::string missing = params_error("forward_kinematics",
                                           std::string(kT) +
                                               "chains:\n"
                                               "  - name: arm\n"
                                               "    rows:\n"
                                               "      - {d: 0, a: 1, alpha: 0, theta_offset: 0}\n"
                                               "      - {d: 0, a: 1, theta_offset: 0}\n"
                                               "    joints: [j, k]\n");
  EXPECT_NE(missing.find("<params of forward_kinematics>:6:9: error: stage type "
                         "'forward_kinematics': parameter 'chains': chain 'arm' row 2 has no "
                         "'alpha' (its keys are d, a, alpha, theta_offset)"),
            std::string::npos) << missing;
  const std::string unknown = params_error("forward_kinematics",
                                           std::string(kT) +
                                               "chains:\n"
                                               "  - name: arm\n"
                                               "    rows:\n"
                                               "      - {d: 0, a: 1, alpah: 0, theta_offset: 0}\n"
                                               "    joints: [j]\n");
  EXPECT_NE(unknown.find(":5:22: error"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("chain 'arm' row 1: unknown key 'alpah' (did you mean 'alpha'?)"),
            std::string::npos) << unknown;
  const std::string positional = params_error("forward_kinematics",
                                              std::string(kT) +
                                                  "chains:\n"
                                                  "  - name: arm\n"
                                                  "    rows:\n"
                                                  "      - [0.27035, 0.069, -1.5708, 0]\n"
                                                  "    joints: [j]\n");
  EXPECT_NE(positional.find(":5:9: error"), std::string::npos) << positional;
  EXPECT_NE(positional.find("chain 'arm' row 1 must be a mapping {d, a, alpha, theta_offset} "
                            "with named keys (metres, radians), not a list (rows are never "
                            "positional)"),
            std::string::npos) << positional;
  const std::string count = params_error("forward_kinematics",
                                         std::string(kT) +
                                             "chains:\n"
                                             "  - name: arm\n"
                                             "    rows:\n"
                                             "      - {d: 0, a: 1, alpha: 0, theta_offset: 0}\n"
                                             "    joints: [j, k]\n");
  EXPECT_NE(count.find("chain 'arm' has 1 rows but 2 joint names"), std::string::npos) << count;
  const std::string not_rigid = params_error(
      "forward_kinematics",
      std::string(kOneLink) +
          "camera_from_robot: {matrix: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}\n");
  EXPECT_NE(not_rigid.find("is not a rotation"), std::string::npos) << not_rigid;
  const std::string chain_key = params_error("forward_kinematics",
                                             std::string(kT) +
                                                 "chains:\n"
                                                 "  - name: arm\n"
                                                 "    movabel: false\n"
                                                 "    rows: [{d: 0, a: 1, alpha: 0, theta_offset: 0}]\n"
                                                 "    joints: [j]\n");
  EXPECT_NE(chain_key.find("unknown key 'movabel' (did you mean 'movable'?)"), std::string::npos)
      << chain_key;
}

TEST(ForwardKinematicsStage, AJointMissingFromTheStateOrNaNIsAnError) {
  StageHarness fk("forward_kinematics", std::string(kOneLink) + kT);
  JointState wrong;
  wrong.names = {"head_pan", "left_s0"};
  wrong.positions = {0.1, 0.2};
  fk.set_input("joints", wrong);
  try {
    fk.run();
    FAIL() << "a missing joint should fail";
  } catch (const plexus::Error& e) {
    EXPECT_STREQ(e.what(), "chain 'arm': joint 'j' is not in the joint state; the state has the "
                           "joints head_pan, left_s0");
  }
  fk.set_input("joints", one_joint(std::nan("")));
  try {
    fk.run();
    FAIL() << "a NaN joint should fail";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("chain 'arm': joint 'j' has position nan"),
              std::string::npos) << e.what();
  }
}

TEST(ForwardKinematicsStage, FixedRowsAndFixedChainsAreNotMovable) {
  const auto s = run_once(std::string(kT) +
                              "chains:\n"
                              "  - name: arm\n"
                              "    rows:\n"
                              "      - {d: 1, a: 0, alpha: 0, theta_offset: 0}\n"
                              "      - {d: 0, a: 1, alpha: 0, theta_offset: 0}\n"
                              "    joints: [\"\", j]\n"
                              "  - name: torso\n"
                              "    movable: false\n"
                              "    base: {xyz: [0, 0, -1], rpy: [0, 0, 0]}\n"
                              "    rows: [{d: 1, a: 0, alpha: 0, theta_offset: 0}]\n"
                              "    joints: [j]\n",
                          one_joint(0.0));
  const SkeletonChain* arm = s->chain("arm");
  ASSERT_NE(arm, nullptr);
  ASSERT_EQ(arm->links(), 2u);
  EXPECT_FALSE(arm->movable(0));  // before any joint
  EXPECT_TRUE(arm->movable(1));
  const SkeletonChain* torso = s->chain("torso");
  ASSERT_NE(torso, nullptr);
  ASSERT_EQ(torso->links(), 1u);
  EXPECT_FALSE(torso->movable(0));
}

// ---- (3) Eq. 5.

TEST(ForwardKinematicsPoints, MPointsPerLinkEquallySpacedThenTheLastVertex) {
  SkeletonChain chain;
  chain.joints = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}};
  chain.link_movable = {1, 1};
  interpolate_chain(chain, 4);
  ASSERT_EQ(chain.points.size(), 4u * 2u + 1u);
  ASSERT_EQ(chain.point_link.size(), chain.points.size());
  for (std::size_t link = 0; link < 2; ++link) {
    const Eigen::Vector3f step = (chain.joints[link + 1] - chain.joints[link]) / 4.0f;
    for (std::size_t j = 0; j < 4; ++j) {
      const std::size_t k = link * 4 + j;
      EXPECT_EQ(chain.point_link[k], link);
      EXPECT_LT((chain.points[k] - (chain.joints[link] + float(j) * step)).norm(), 1e-6f) << k;
    }
  }
  EXPECT_EQ(chain.points.back(), chain.joints.back());
  EXPECT_EQ(chain.point_link.back(), 1u);
}

TEST(ForwardKinematicsPoints, TheStageGivesMTimesLinksPlusOnePointsPerChain) {
  const std::string chains = readme_chains();
  ASSERT_FALSE(chains.empty());
  const auto s = run_once(chains + kT + "points_per_link: 3\n",
                          baxter_state(kJointVectors[2], kJointVectors[4]));
  for (const auto& chain : s->chains) {
    EXPECT_EQ(chain.points.size(), 3 * chain.links() + 1) << chain.name;
    for (std::size_t k = 0; k + 1 < chain.points.size(); ++k) {
      const std::uint32_t link = chain.point_link[k];
      const float spacing = (chain.joints[link + 1] - chain.joints[link]).norm() / 3.0f;
      // x_{k+1} is the next point of the same link, or the link's end (the next link's x_0).
      EXPECT_NEAR((chain.points[k + 1] - chain.points[k]).norm(), spacing, 1e-5) << chain.name;
    }
  }
  EXPECT_EQ(s->point_count(), 3 * (7 + 7 + 4) + 3u);
}

}  // namespace
}  // namespace plexus::filters
