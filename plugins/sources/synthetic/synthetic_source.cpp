// synthetic_source.cpp — the `synthetic` source stage: a depth camera walking through a
// ray-cast scene, with ground truth (labels, objects) and the exact pose. The default demo
// source: no sensor, nothing to download.
#include <cmath>
#include <memory>
#include <string>

#include "plexus/error.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/stage.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/pose.hpp"
#include "depth_camera_params.hpp"
#include "scene.hpp"
#include "scene_objects.hpp"

namespace plexus::sources {
namespace {

constexpr const char* kCameraFrame = "camera";
constexpr double kPi = 3.14159265358979323846;

class SyntheticSource final : public Stage {
 public:
  static StageContract contract() {
    ContractBuilder builder("synthetic", StageKind::source);
    builder
        .doc("A pinhole depth camera walking forward through a ray-cast scene (preset "
             "lola_walk: floor, boxes, cylinders, spheres, one object crossing the path), with "
             "Kinect-like noise (sigma = k z^2) and 1 mm depth steps. Deterministic for a seed. "
             "Ground truth comes along: per-pixel labels, the objects, the exact pose.")
        .output<Cloud>("cloud", "organized width x height, frame 'camera', NaN where nothing "
                                "is hit within max_range")
            .has(plexus::property::organized, "yes")
            .has(plexus::property::frame, kCameraFrame)
        .output<Pose>("pose", "world from camera (world: x forward, y left, z up, on the floor "
                              "at the start)")
            .has(plexus::property::frame, kWorldFrame)
            .has(plexus::property::sensor_frame, kCameraFrame)
        .output<Labels>("labels", "per pixel: 0 floor or nothing, k for object k (1..N)")
        .output<SceneObjects>("objects", "the ground-truth objects at the frame's time")
        .param(ParamSpec::choice("preset", "lola_walk", {"lola_walk", "empty_floor"})
                   .doc("lola_walk: 9 objects (the 9th crosses the path); empty_floor: the "
                        "floor alone"))
        .param(ParamSpec::integer("frames", 300).at_least(0)
                   .doc("frames before the stream ends; 0 = endless"))
        .param(ParamSpec::real("rate_hz", 30.0).unit("Hz").at_least(1e-3)
                   .doc("frame rate: frame f is stamped f / rate_hz (the source does not sleep)"))
        .param(ParamSpec::integer("seed", 0).at_least(0)
                   .doc("noise seed: the same seed gives byte-identical frames"));
    return add_depth_camera_params(builder)
        .param(ParamSpec::real("camera_height", 1.75).unit("m").at_least(1e-3)
                   .doc("height of the camera above the floor"))
        .param(ParamSpec::real("camera_pitch", 40.0).unit("deg").range(-90.0, 90.0)
                   .doc("below horizontal; 40 deg at 1.75 m sees the floor from 0.83 m to 6.4 m"))
        .param(ParamSpec::real("walk_speed", 0.4).unit("m/s")
                   .doc("the camera moves along world +x"))
        .param(ParamSpec::real("crossing_speed", 0.3).unit("m/s")
                   .doc("lola_walk: speed of the object crossing the path in -y (it is on the "
                        "path, 4.5 m ahead of the start, at t = 5 s)"))
        .check(plexus::check_by_throwing(&camera_of))
        .build();
  }

  void configure(const Params& p) override {
    const PinholeCamera camera = camera_of(p);

    depth_ = depth_model_of(p);
    frames_ = p.integer("frames");
    rate_hz_ = p.real("rate_hz");
    camera_height_ = p.real("camera_height");
    camera_pitch_ = p.real("camera_pitch") * kPi / 180.0;
    walk_speed_ = p.real("walk_speed");
    scene_ = p.string("preset") == "empty_floor" ? empty_floor_scene()
                                                 : lola_walk_scene(p.real("crossing_speed"));
    caster_ = std::make_unique<RayCaster>(camera);
  }

  void process(StageContext& ctx) override {
    const std::int64_t frame = ctx.frame();
    if (frames_ > 0 && frame >= frames_) {
      ctx.end_of_stream();
      return;
    }
    const double t = static_cast<double>(frame) / rate_hz_;
    ctx.set_stamp(t);

    auto pose = std::make_shared<Pose>();
    pose->world_from_sensor = walking_camera_pose(camera_height_, camera_pitch_, walk_speed_ * t);
    pose->frame_id = kWorldFrame;
    pose->sensor_frame_id = kCameraFrame;
    pose->stamp = t;

    auto objects = std::make_shared<SceneObjects>();
    objects->objects = scene_.objects_at(t);
    objects->stamp = t;

    auto cloud = std::make_shared<Cloud>();
    auto labels = std::make_shared<Labels>();
    caster_->render(objects->objects, scene_.floor, pose->world_from_sensor, depth_,
                    static_cast<std::uint64_t>(frame), cloud->points, labels->values);
    cloud->frame_id = kCameraFrame;
    cloud->stamp = t;
    labels->frame_id = kCameraFrame;
    labels->stamp = t;

    ctx.output<Cloud>("cloud", std::move(cloud));
    ctx.output<Pose>("pose", std::move(pose));
    ctx.output<Labels>("labels", std::move(labels));
    ctx.output<SceneObjects>("objects", std::move(objects));
  }

 private:
  Scene scene_;
  DepthModel depth_;
  std::unique_ptr<RayCaster> caster_;
  std::int64_t frames_ = 0;
  double rate_hz_ = 30.0;
  double camera_height_ = 1.75;
  double camera_pitch_ = 0.0;
  double walk_speed_ = 0.0;
};

PluginManifest manifest() {
  PluginManifest m("synthetic");
  m.stage<SyntheticSource>();
  m.port_type<SceneObjects>("ground-truth objects of a synthetic scene: label, shape (box, "
                            "cylinder, sphere), centre, size, yaw, velocity, in the world frame");
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
