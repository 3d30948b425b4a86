// forward_kinematics.cpp — DH chains read from the pipeline's nested YAML, the skeleton of a
// joint state in the camera frame (seed 001, eqs. 2, 3, 5).
#include "forward_kinematics.hpp"

#include <cmath>
#include <cstdlib>
#include <set>

#include "plexus/diagnostics.hpp"
#include "plexus/error.hpp"

namespace plexus::filters {
namespace {

using Kind = RawValue::Kind;

const std::vector<std::string> kRowKeys = {"d", "a", "alpha", "theta_offset"};
const std::vector<std::string> kChainKeys = {"name", "base", "rows", "joints", "movable"};

std::string key_list(const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

// The value of `key` in mapping `map`, or nullptr.
const RawValue* find(const RawValue& map, const std::string& key) {
  for (const auto& [k, v] : map.entries)
    if (k.scalar == key) return &v;
  return nullptr;
}

// Refuses keys of `map` outside `allowed` (with a did-you-mean) and missing `required` ones.
void check_keys(const RawValue& map, const std::vector<std::string>& allowed,
                const std::vector<std::string>& required, const std::string& param,
                const std::string& what) {
  for (const auto& [k, v] : map.entries) {
    bool known = false;
    for (const auto& a : allowed) known = known || k.scalar == a;
    if (!known)
      throw ParamValueError(param, k.where,
                            what + ": unknown key '" + k.scalar + "'" +
                                did_you_mean(k.scalar, allowed) + "; its keys are " +
                                key_list(allowed));
  }
  for (const auto& r : required)
    if (!find(map, r))
      throw ParamValueError(param, map.where,
                            what + " has no '" + r + "' (its keys are " + key_list(allowed) + ")");
}

double number(const RawValue& v, const std::string& param, const std::string& what) {
  if (v.kind == Kind::scalar && !v.quoted && !v.scalar.empty()) {
    const char* begin = v.scalar.c_str();
    char* end = nullptr;
    const double x = std::strtod(begin, &end);
    if (end == begin + v.scalar.size() && std::isfinite(x)) return x;
  }
  throw ParamValueError(param, v.where, what + " must be a finite number, not " + v.describe());
}

Eigen::Vector3d vector3(const RawValue& v, const std::string& param, const std::string& what) {
  if (v.kind != Kind::sequence || v.items.size() != 3)
    throw ParamValueError(param, v.where,
                          what + " must be a list of 3 numbers like [0, 0, 1], not " +
                              (v.kind == Kind::sequence
                                   ? "a list of " + std::to_string(v.items.size())
                                   : v.describe()));
  return {number(v.items[0], param, what), number(v.items[1], param, what),
          number(v.items[2], param, what)};
}

Eigen::Isometry3d one_transform(const RawValue& v, const std::string& param,
                                const std::string& what) {
  if (v.kind != Kind::mapping)
    throw ParamValueError(param, v.where,
                          what + " must be {xyz: [x, y, z], rpy: [r, p, y]} or {matrix: [[..], "
                                 "[..], [..], [..]]}, not " + v.describe());
  if (const RawValue* m = find(v, "matrix")) {
    check_keys(v, {"matrix"}, {}, param, what);
    if (m->kind != Kind::sequence || m->items.size() != 4)
      throw ParamValueError(param, m->where, what + ": a matrix is 4 rows of 4 numbers");
    Eigen::Matrix4d t;
    for (int r = 0; r < 4; ++r) {
      const RawValue& row = m->items[std::size_t(r)];
      if (row.kind != Kind::sequence || row.items.size() != 4)
        throw ParamValueError(param, row.where,
                              what + ": matrix row " + std::to_string(r + 1) +
                                  " must be a list of 4 numbers");
      for (int c = 0; c < 4; ++c) t(r, c) = number(row.items[std::size_t(c)], param, what);
    }
    if ((t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      throw ParamValueError(param, m->items[3].where,
                            what + ": the last row of a rigid transform is [0, 0, 0, 1]");
    const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
    const double off = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (off > 1e-6 || r.determinant() < 0.0)
      throw ParamValueError(param, m->where,
                            what + ": the upper-left 3x3 block is not a rotation (|R Rt - I| = " +
                                format_number(off) + ", det = " + format_number(r.determinant()) +
                                "): give a rigid transform");
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = r;
    out.translation() = t.topRightCorner<3, 1>();
    return out;
  }
  check_keys(v, {"xyz", "rpy"}, {"xyz", "rpy"}, param, what);
  const Eigen::Vector3d xyz = vector3(*find(v, "xyz"), param, what + " xyz");
  const Eigen::Vector3d rpy = vector3(*find(v, "rpy"), param, what + " rpy");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translate(xyz);
  out.rotate(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
  return out;
}

DhRow read_row(const RawValue& v, const std::string& param, const std::string& what) {
  if (v.kind != Kind::mapping)
    throw ParamValueError(param, v.where,
                          what + " must be a mapping {d, a, alpha, theta_offset} with named keys "
                                 "(metres, radians), not " + v.describe() +
                                 (v.kind == Kind::sequence ? " (rows are never positional)" : ""));
  check_keys(v, kRowKeys, kRowKeys, param, what);
  DhRow row;
  row.d = number(*find(v, "d"), param, what + " d");
  row.a = number(*find(v, "a"), param, what + " a");
  row.alpha = number(*find(v, "alpha"), param, what + " alpha");
  row.theta_offset = number(*find(v, "theta_offset"), param, what + " theta_offset");
  return row;
}

FkChain read_chain(const RawValue& v, std::size_t index, const std::string& param) {
  const std::string what = "chain " + std::to_string(index + 1);
  if (v.kind != Kind::mapping)
    throw ParamValueError(param, v.where,
                          what + " must be a mapping {" + key_list(kChainKeys) + "}, not " +
                              v.describe());
  check_keys(v, kChainKeys, {"name", "rows", "joints"}, param, what);
  FkChain chain;
  const RawValue& name = *find(v, "name");
  if (name.kind != Kind::scalar || name.scalar.empty())
    throw ParamValueError(param, name.where, what + ": name must be a non-empty string");
  chain.dh.name = name.scalar;
  const std::string who = "chain '" + chain.dh.name + "'";
  if (const RawValue* base = find(v, "base"))
    chain.dh.base_from_chain = read_transform(*base, param, who + " base");
  if (const RawValue* movable = find(v, "movable")) {
    if (movable->kind != Kind::scalar || movable->quoted ||
        (movable->scalar != "true" && movable->scalar != "false"))
      throw ParamValueError(param, movable->where,
                            who + ": movable must be true or false, not " + movable->describe());
    chain.movable = movable->scalar == "true";
  }
  const RawValue& rows = *find(v, "rows");
  if (rows.kind != Kind::sequence || rows.items.empty())
    throw ParamValueError(param, rows.where,
                          who + ": rows must be a non-empty list of {d, a, alpha, theta_offset}");
  for (std::size_t i = 0; i < rows.items.size(); ++i)
    chain.dh.rows.push_back(read_row(rows.items[i], param, who + " row " + std::to_string(i + 1)));
  const RawValue& joints = *find(v, "joints");
  if (joints.kind != Kind::sequence)
    throw ParamValueError(param, joints.where,
                          who + ": joints must be a list with one joint name per row (\"\" or "
                                "null for a row no joint turns)");
  if (joints.items.size() != rows.items.size())
    throw ParamValueError(param, joints.where,
                          who + " has " + std::to_string(rows.items.size()) + " rows but " +
                              std::to_string(joints.items.size()) +
                              " joint names: give one per row (\"\" or null for a fixed row)");
  for (const auto& j : joints.items) {
    if (j.kind == Kind::null) {
      chain.dh.joints.emplace_back();
    } else if (j.kind == Kind::scalar) {
      chain.dh.joints.push_back(j.scalar);
    } else {
      throw ParamValueError(param, j.where,
                            who + ": a joint name must be a string or null, not " + j.describe());
    }
  }
  return chain;
}

std::vector<FkChain> read_chains(const RawValue& v, const std::string& param) {
  if (v.kind != Kind::sequence || v.items.empty())
    throw ParamValueError(param, v.where,
                          "must be a non-empty list of chains {" + key_list(kChainKeys) +
                              "}, not " + v.describe());
  std::vector<FkChain> chains;
  std::set<std::string> names;
  for (std::size_t i = 0; i < v.items.size(); ++i) {
    chains.push_back(read_chain(v.items[i], i, param));
    if (!names.insert(chains.back().dh.name).second)
      throw ParamValueError(param, find(v.items[i], "name")->where,
                            "two chains are named '" + chains.back().dh.name + "'");
  }
  return chains;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// Eq. 4 done as it should be: the rigid least-squares fit of robot -> camera on the pairs.
RigidFit fit_calibration(const RawValue& v, const std::string& param) {
  if (v.kind != Kind::sequence)
    throw ParamValueError(param, v.where,
                          "must be a list of pairs {robot: [x, y, z], camera: [x, y, z]}, not " +
                              v.describe());
  std::vector<Eigen::Vector3d> robot, camera;
  for (std::size_t i = 0; i < v.items.size(); ++i) {
    const RawValue& pair = v.items[i];
    const std::string what = "pair " + std::to_string(i + 1);
    if (pair.kind != Kind::mapping)
      throw ParamValueError(param, pair.where,
                            what + " must be a mapping {robot: [x, y, z], camera: [x, y, z]}, not " +
                                pair.describe());
    check_keys(pair, {"robot", "camera"}, {"robot", "camera"}, param, what);
    robot.push_back(vector3(*find(pair, "robot"), param, what + " robot"));
    camera.push_back(vector3(*find(pair, "camera"), param, what + " camera"));
  }
  try {
    return fit_rigid_transform(robot, camera);
  } catch (const Error& e) {
    std::string message = replace_all(e.what(), "the first points", "the robot-frame points");
    message = replace_all(message, "the second points", "the camera-frame points");
    throw ParamError(param, message);
  }
}

}  // namespace

Eigen::Isometry3d read_transform(const RawValue& value, const std::string& param,
                                 const std::string& what) {
  if (value.kind != Kind::sequence) return one_transform(value, param, what);
  if (value.items.empty())
    throw ParamValueError(param, value.where, what + ": an empty list of transforms");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < value.items.size(); ++i)
    out = out * one_transform(value.items[i], param, what + " part " + std::to_string(i + 1));
  return out;
}

ForwardKinematicsConfig read_forward_kinematics_config(const Params& params) {
  ForwardKinematicsConfig config;
  config.chains = read_chains(params.yaml("chains"), "chains");
  config.points_per_link = static_cast<std::size_t>(params.integer("points_per_link"));
  config.frame = params.string("frame");
  const bool matrix = params.has("camera_from_robot");
  const bool pairs = params.has("calibration_pairs");
  if (matrix && pairs)
    throw ParamError("calibration_pairs",
                     "give T either as camera_from_robot or as calibration_pairs, not both");
  if (!matrix && !pairs)
    throw ParamError("camera_from_robot",
                     "the robot -> camera transform T (eq. 3) is needed: set camera_from_robot "
                     "({xyz, rpy} or {matrix}) or calibration_pairs (>= 3 non-collinear pairs)");
  if (matrix) {
    config.camera_from_robot =
        read_transform(params.yaml("camera_from_robot"), "camera_from_robot", "camera_from_robot");
  } else {
    const RigidFit fit = fit_calibration(params.yaml("calibration_pairs"), "calibration_pairs");
    const double max_rms = params.real("calibration_max_rms");
    if (fit.rms > max_rms)
      throw ParamError("calibration_pairs",
                       "the best rigid fit leaves an RMS residual of " + format_number(fit.rms) +
                           " m, above calibration_max_rms = " + format_number(max_rms) +
                           " m: are the pairs in the same order on both sides, in metres?");
    config.camera_from_robot = fit.to_from_from;
    config.calibration_rms = fit.rms;
  }
  return config;
}

void interpolate_chain(SkeletonChain& chain, std::size_t m) {
  chain.points.clear();
  chain.point_link.clear();
  const std::size_t links = chain.links();
  chain.points.reserve(links * m + 1);
  chain.point_link.reserve(links * m + 1);
  for (std::size_t i = 0; i < links; ++i) {
    const Eigen::Vector3f& from = chain.joints[i];
    const Eigen::Vector3f step = (chain.joints[i + 1] - from) / static_cast<float>(m);
    for (std::size_t j = 0; j < m; ++j) {
      chain.points.push_back(from + static_cast<float>(j) * step);  // seed 001, eq. 5
      chain.point_link.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (!chain.joints.empty()) {
    chain.points.push_back(chain.joints.back());  // j = m of the last link
    chain.point_link.push_back(static_cast<std::uint32_t>(links == 0 ? 0 : links - 1));
  }
}

ForwardKinematics::ForwardKinematics(ForwardKinematicsConfig config)
    : config_(std::move(config)) {}

void ForwardKinematics::compute(const JointState& state, Skeleton& out) {
  out.frame_id = config_.frame;
  out.stamp = state.stamp;
  out.chains.resize(config_.chains.size());
  for (std::size_t c = 0; c < config_.chains.size(); ++c) {
    const FkChain& chain = config_.chains[c];
    angles_.assign(chain.dh.rows.size(), 0.0);
    for (std::size_t i = 0; i < chain.dh.joints.size(); ++i) {
      const std::string& joint = chain.dh.joints[i];
      if (joint.empty()) continue;
      const std::optional<double> q = state.position(joint);
      if (!q) {
        std::string names;
        for (const auto& n : state.names) names += (names.empty() ? "" : ", ") + n;
        throw Error("chain '" + chain.dh.name + "': joint '" + joint +
                    "' is not in the joint state" + did_you_mean(joint, state.names) +
                    "; the state has " +
                    (names.empty() ? std::string("no joints") : "the joints " + names));
      }
      if (!std::isfinite(*q))
        throw Error("chain '" + chain.dh.name + "': joint '" + joint + "' has position " +
                    format_number(*q) + " in the joint state (stamp " +
                    format_number(state.stamp) + "): a position must be finite");
      angles_[i] = *q;
    }
    const ChainPolyline line = dh_polyline(chain.dh, angles_);  // seed 001, eq. 2
    SkeletonChain& sc = out.chains[c];
    sc.name = chain.dh.name;
    sc.joints.resize(line.vertices.size());
    for (std::size_t v = 0; v < line.vertices.size(); ++v)
      sc.joints[v] = (config_.camera_from_robot * line.vertices[v]).cast<float>();  // eq. 3
    sc.link_movable.resize(line.link_movable.size());
    for (std::size_t l = 0; l < line.link_movable.size(); ++l)
      sc.link_movable[l] = (line.link_movable[l] != 0 && chain.movable) ? 1 : 0;
    sc.end_effector = sc.joints.back();
    interpolate_chain(sc, config_.points_per_link);
  }
}

}  // namespace plexus::filters
