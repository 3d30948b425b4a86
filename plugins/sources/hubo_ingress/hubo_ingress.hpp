// hubo_ingress.hpp — seed 002's embedded scene: Hubo 2+ on flat ground walking (a unicycle
// with gait sway) toward a golf-cart-like utility vehicle past a few boxes, seen by the two
// Xtion depth + colour cameras of its head (45° apart in pitch, the head 30° down). Every
// surface carries a procedural texture so that visual odometry has corners to track. The
// `hubo_ingress` source stage (hubo_ingress_stage.cpp) wraps it; tests and the bench use it
// directly:
//
//   using namespace plexus::sources;
//   HuboIngress scene(HuboIngressConfig{});       // the robot at the start, standing
//   scene.advance(1.0 / 30, {0.5, 0.0});          // walk 1/30 s at v = 0.5 m/s, w = 0
//   HuboCameraFrame frame;
//   scene.render(0, 1, frame);                    // camera 0 (upper) at now(), frame 1's noise
//   const Eigen::Isometry3d entry = scene.entry_pose();   // P_entry, world
//
// Frames: world z up, ground z = 0 (README.md has the coordinates). The vehicle frame has x
// forward, y toward the driver's side (seed §V), origin at the body's centre on the ground;
// the passenger-side doorway is its -y side. Pure functions of the configuration and the
// command sequence (counter-based noise).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "depth_camera.hpp"

namespace plexus::sources {

// A box standing on the ground, yawed about z (world frame): an obstacle of the approach.
struct GroundBox {
  double x = 0.0, y = 0.0, yaw = 0.0;              // centre m, m; rad
  double length = 0.4, width = 0.4, height = 0.5;  // m along its x, y, z
};

struct HuboIngressConfig {
  double start_x = 0.0, start_y = 0.0, start_yaw = 0.0;           // m, m, rad
  double vehicle_x = 4.0, vehicle_y = 0.0, vehicle_yaw = -1.5707963267948966;  // rad
  double floor_height = 0.25;  // m: the vehicle floor, steppable (§III: [0.15, 0.40])
  double standoff = 0.25;      // m: P_entry before the doorway edge's midpoint
  std::vector<GroundBox> obstacles = {
      {1.6, -0.1, 0.35, 0.4, 0.4, 0.5},
      {2.3, 0.9, 0.0, 0.5, 0.3, 0.8},
      {2.4, -1.1, 0.8, 0.3, 0.3, 0.3},
  };
  double robot_radius = 0.2;        // m: closer to an obstacle footprint is a contact
  double max_linear_speed = 1.0;    // m/s (§II: maximum 1.0, normal 0.5)
  double max_angular_speed = 1.0;   // rad/s
  double sway_frequency = 1.8;      // Hz
  double sway_lateral = 0.03;       // m, amplitude while walking
  double sway_pitch = 0.034906585039886591;  // rad (2°), amplitude while walking
  double sway_ramp = 0.25;          // s: time constant of the sway starting and stopping
  double head_height = 1.2;         // m: the head frame above the ground
  double head_pitch = 0.52359877559829887;   // rad (30°) below the horizontal (§II)
  double pitch_difference = 0.78539816339744831;  // rad (45°) between the cameras (§II)
  double camera_offset = 0.03;      // m: camera 0 this far above the head frame, camera 1 below
  PinholeCamera camera;             // 320 × 240, set from hfov / vfov by the stage
  DepthModel depth;                 // depth.seed is the scene's seed
  double texture_cell = 0.1;        // m: the coarse cell of the procedural texture
  double color_noise = 2.0;         // grey levels, sigma of the colour's pixel noise
  double zone_x = 0.05, zone_y = 0.05;  // m: the target zone's half-sizes (§V)
  double zone_theta = 0.043633231299858237;  // rad (2.5°)
  HuboIngressConfig();
};

// A pinhole camera of width × height pixels seeing hfov × vfov (rad), centred.
PinholeCamera hubo_camera(int width, int height, double hfov, double vfov);

// What one camera sees: the cloud (optical frame, organized, NaN = no return), the registered
// depth (CV_16UC1 mm, 0 = no return) and colour (CV_8UC3 BGR), and which surface each pixel
// hit (-1 none, 0 ground, then the scene's primitives in order).
struct HuboCameraFrame {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cv::Mat depth;
  cv::Mat color;
  std::vector<int> surface;
};

// The robot's error to P_entry in door coordinates (x along the entry heading, y along the
// door, theta the heading's difference) and whether it is in the target zone.
struct EntryError {
  double dx = 0.0, dy = 0.0, dtheta = 0.0;
  bool in_zone = false;
};

class HuboIngress {
 public:
  explicit HuboIngress(const HuboIngressConfig& config);

  // Walks `dt` seconds (≥ 0) at the command (clamped): v forward m/s, w rad/s.
  void advance(double dt, const Eigen::Vector2d& command);
  // The same at a body velocity (vx forward, vy left m/s, w rad/s): a sidestep has vy only.
  void advance(double dt, double vx, double vy, double w);
  // Camera `index` (0 upper, 1 lower) at now(); the noise depends on (seed, index, frame).
  // Each ray tests only the primitives whose projected bounds cover its 16 × 16 pixel tile and
  // that can lie nearer than its nearest hit so far.
  void render(int index, std::uint64_t frame, HuboCameraFrame& out) const;
  // The same, bit for bit, by the straightforward path (every ray against every primitive, the
  // shading recomputed per pixel): for the identity test and the bench only.
  void render_reference(int index, std::uint64_t frame, HuboCameraFrame& out) const;

  double now() const { return t_; }
  // The unicycle's point (between the feet) and heading, without sway.
  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }
  double distance_walked() const { return distance_; }
  std::int64_t contacts() const { return contacts_; }
  double sway_amplitude() const { return amplitude_; }
  // The torso with its sway (lateral offset, pitch), on the ground: the truth output.
  Eigen::Isometry3d world_from_base() const;
  // The head frame: level in the torso, head_height up; a camera's body (x forward, z up) in
  // it: camera_offset up (0) or down (1), pitched head_pitch -/+ pitch_difference / 2 down.
  Eigen::Isometry3d world_from_head() const;
  Eigen::Isometry3d head_from_camera(int index) const;
  Eigen::Isometry3d world_from_optical(int index) const;
  // The vehicle frame in the world, the floor rectangle's corners (world, counter-clockwise,
  // the first two the doorway edge) and P_entry.
  Eigen::Isometry3d world_from_vehicle() const;
  std::array<Eigen::Vector2d, 4> floor_corners() const;
  Eigen::Isometry3d entry_pose() const;
  EntryError entry_error() const;
  // Horizontal distance from (x, y) to the nearest footprint (obstacles, the vehicle's body).
  double clearance(double x, double y) const;
  const HuboIngressConfig& config() const { return config_; }

  // The true floor rectangle in the vehicle frame: x in [kFloorX0, kFloorX1], |y| ≤ half width.
  static constexpr double kFloorX0 = -0.1, kFloorX1 = 0.5, kHalfWidth = 0.6;
  static constexpr double kHalfLength = 1.2;

  struct Primitive {
    bool capsule = false;
    Eigen::Isometry3d world_from_local = Eigen::Isometry3d::Identity();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  // capsule, world
    double radius = 0.0;
    Eigen::Vector3d color = Eigen::Vector3d::Ones();  // BGR in [0, 1]
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };
  const std::vector<Primitive, Eigen::aligned_allocator<Primitive>>& primitives() const {
    return primitives_;
  }

 private:
  void build_scene();
  Eigen::Vector3d shade_reference(int surface, const Eigen::Vector3d& hit) const;
  // The last coarse and fine texture cells shade() hashed: neighbouring pixels mostly share
  // them (a 0.1 m cell spans about 14 pixels at 2 m), and the hash is a pure function.
  struct TextureCells {
    std::uint64_t key[2] = {~0ULL, ~0ULL};
    std::int64_t i[2] = {0, 0}, j[2] = {0, 0};
    double value[2] = {0.0, 0.0};
  };
  Eigen::Vector3d shade(int surface, const Eigen::Vector3d& hit, TextureCells& cells) const;
  // The ray cast of one camera: the nearest hit's depth per pixel (kNoHit none) and surface;
  // every ray against every primitive, or against its tile's candidates (the same result).
  void cast_reference(const Eigen::Isometry3d& camera, std::vector<double>& depth,
                      std::vector<int>& surface) const;
  void cast(const Eigen::Isometry3d& camera, std::vector<double>& depth,
            std::vector<int>& surface) const;
  // The cast's depths to the frame: the noisy cloud, the depth image and the shaded colour,
  // by shade_reference and std::lround, or by shade and their inline equivalents.
  template <bool kReference>
  void develop(int index, std::uint64_t frame, const Eigen::Isometry3d& camera,
               const std::vector<double>& depth, HuboCameraFrame& out) const;

  HuboIngressConfig config_;
  PixelRays rays_;
  std::vector<Primitive, Eigen::aligned_allocator<Primitive>> primitives_;
  // Per primitive, what shade() would otherwise recompute per pixel (the same expressions, so
  // the same bits): the box's inverse pose, the capsule's unit axis and length; and the eight
  // corners (world) of a box holding it, whose projection bounds it in the image.
  struct ShadingFrame {
    Eigen::Isometry3d local_from_world = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double length = 0.0;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };
  std::vector<ShadingFrame, Eigen::aligned_allocator<ShadingFrame>> shading_;
  std::vector<std::array<Eigen::Vector3d, 8>> corners_;
  double t_ = 0.0;
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
  double amplitude_ = 0.0;
  bool blocked_ = false;
  double distance_ = 0.0;
  std::int64_t contacts_ = 0;
};

}  // namespace plexus::sources
