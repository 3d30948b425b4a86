// render_png_stage.cpp — the render_png sink: every `every`-th frame as a PNG (camera view
// with the SSVs projected, and a top view of the world), and the plugin's manifest.
#include <filesystem>

#include "plexus/frame_files.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "render_png.hpp"
#include "robot_render.hpp"

namespace plexus::sinks {
namespace {

class RenderPng final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("render_png", plexus::StageKind::sink)
        .doc("Draws every `every`-th frame as a PNG of two panels side by side (headless). "
             "Left, the camera view: the colour image, else the depth image in false colour, "
             "else the organized camera-frame cloud's z in false colour (near red, far blue, "
             "black where nothing was measured), else black; the obstacles' SSVs are projected "
             "onto it with the intrinsics (the images', else fx fy cx cy) and outlined in their "
             "id's colour with the id written beside them. Right, a top view of the world, "
             "world x up and y to the left, `extent` m around the camera each way with a 0.5 m "
             "grid: the camera (a triangle pointing along its heading, and its field of view), "
             "the clusters' points (subsampled), and the SSVs in their id's colour, filled for "
             "real obstacles and dashed and lighter for phantoms. One file per drawn frame, "
             "<path>/frame_000000.png, ... (the frame number: name order is frame order), "
             "written under a temporary name and renamed.")
        .input<plexus::Obstacles>("obstacles", "the obstacles, world frame")
            .needs(plexus::property::frame, plexus::kWorldFrame)
        .input<plexus::Pose>("pose", "the camera's pose in the world")
            .needs(plexus::property::frame, plexus::kWorldFrame)
        .optional_input<plexus::DepthImage>("depth", "left-panel background, in false colour")
        .optional_input<plexus::ColorImage>("color", "left-panel background (preferred)")
        .optional_input<plexus::Cloud>(
            "cloud", "camera-frame organized cloud: left-panel background when no image")
            .needs(plexus::property::organized, "yes")
            .needs_same(plexus::property::frame, "pose", plexus::property::sensor_frame)
        .optional_input<plexus::Clusters>("clusters", "world-frame clusters for the top view")
            .needs(plexus::property::frame, plexus::kWorldFrame)
        .param(ParamSpec::output_path("path", "pictures")
                   .doc("folder the pictures go into, created when missing"))
        .param(ParamSpec::integer("every", 1).at_least(1).doc("draw frames 0, every, 2 every, ..."))
        .param(ParamSpec::real("extent", 3.0).unit("m").at_least(0.1)
                   .doc("top view: metres around the camera each way"))
        .param(ParamSpec::real("fx", 525).unit("px").at_least(1e-6)
                   .doc("focal length when no image gives the intrinsics"))
        .param(ParamSpec::real("fy", 525).unit("px").at_least(1e-6)
                   .doc("focal length when no image gives the intrinsics"))
        .param(ParamSpec::real("cx", 319.5).unit("px").at_least(0)
                   .doc("principal point when no image gives the intrinsics; the blank left "
                        "panel is 2 (cx + 0.5) wide"))
        .param(ParamSpec::real("cy", 239.5).unit("px").at_least(0)
                   .doc("principal point when no image gives the intrinsics; the blank left "
                        "panel is 2 (cy + 0.5) high"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    folder_ = plexus::create_output_folder(p.path("path"), "path");
    every_ = p.integer("every");
    options_.extent = p.real("extent");
    options_.intrinsics = {p.real("fx"), p.real("fy"), p.real("cx"), p.real("cy")};
  }

  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() % every_ != 0) return;
    const auto obstacles = ctx.input<plexus::Obstacles>("obstacles");
    const auto pose = ctx.input<plexus::Pose>("pose");
    const auto depth = ctx.input<plexus::DepthImage>("depth");
    const auto color = ctx.input<plexus::ColorImage>("color");
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto clusters = ctx.input<plexus::Clusters>("clusters");
    plexus::sinks::RenderScene scene{*obstacles, *pose};
    scene.depth = depth.get();
    scene.color = color.get();
    scene.cloud = cloud.get();
    scene.clusters = clusters.get();
    options_.frame = ctx.frame();
    plexus::sinks::write_png(folder_ / plexus::frame_file_name(ctx.frame(), "png"),
                             plexus::sinks::render(scene, options_));
    ctx.results().count("pictures");
  }

  void finish(plexus::Results& results) override { results.set("path", folder_.string()); }

 private:
  std::filesystem::path folder_;
  std::int64_t every_ = 1;
  plexus::sinks::RenderOptions options_;
};

// Seed 001's pictures: the camera's view by category, the skeleton, spheres and collisions.
class RenderRobotPng final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("render_robot_png", plexus::StageKind::sink)
        .doc("Draws every `every`-th frame of a self-identification pipeline (seed 001, Figs. "
             "10, 11, 14) as a PNG of the camera's view: the organized cloud's points, grey by "
             "depth outside the region of interest and coloured by category inside it (robot "
             "orange, obstacles green, the operated object blue, other ROI points pale), the "
             "skeleton and its interpolation points in red, the sphere model's outlines (white "
             "on movable links), and per arm the collision points (p_cr magenta, filtered p_co "
             "cyan, with the clearance) and the avoidance velocity as an arrow to where p_cr "
             "would be after 0.5 s. One file per drawn frame, <path>/frame_000000.png, ...")
        .input<plexus::Cloud>("cloud", "the organized camera-frame cloud")
            .needs(plexus::property::organized, "yes")
        .input<plexus::Labels>("categories", "robot_category values of the ROI points")
        .input<plexus::IndexMap>("index_map", "original point -> ROI point (skeleton_roi's)")
        .optional_input<plexus::Skeleton>("skeleton", "drawn in red")
        .optional_input<plexus::SphereModel>("spheres", "drawn as outlines")
        .optional_input<plexus::CollisionPoints>("collisions", "drawn per arm")
        .param(ParamSpec::output_path("path", "pictures")
                   .doc("folder the pictures go into, created when missing"))
        .param(ParamSpec::integer("every", 1).at_least(1).doc("draw frames 0, every, 2 every, ..."))
        .param(ParamSpec::real("fx", 525).unit("px").at_least(1e-6).doc("the camera's focal length"))
        .param(ParamSpec::real("fy", 525).unit("px").at_least(1e-6).doc("the camera's focal length"))
        .param(ParamSpec::real("cx", 319.5).unit("px").doc("the camera's principal point"))
        .param(ParamSpec::real("cy", 239.5).unit("px").doc("the camera's principal point"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    folder_ = plexus::create_output_folder(p.path("path"), "path");
    every_ = p.integer("every");
    intrinsics_ = {p.real("fx"), p.real("fy"), p.real("cx"), p.real("cy")};
  }

  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() % every_ != 0) return;
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto categories = ctx.input<plexus::Labels>("categories");
    const auto index_map = ctx.input<plexus::IndexMap>("index_map");
    const auto skeleton = ctx.input<plexus::Skeleton>("skeleton");
    const auto spheres = ctx.input<plexus::SphereModel>("spheres");
    const auto collisions = ctx.input<plexus::CollisionPoints>("collisions");
    plexus::sinks::RobotScene scene{*cloud};
    scene.categories = &categories->values;
    scene.roi_of_point = &index_map->target;
    scene.skeleton = skeleton.get();
    scene.spheres = spheres.get();
    scene.collisions = collisions.get();
    plexus::sinks::write_png(folder_ / plexus::frame_file_name(ctx.frame(), "png"),
                             plexus::sinks::render_robot(scene, intrinsics_));
    ctx.results().count("pictures");
  }

  void finish(plexus::Results& results) override { results.set("path", folder_.string()); }

 private:
  std::filesystem::path folder_;
  std::int64_t every_ = 1;
  plexus::sinks::PinholeIntrinsics intrinsics_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("render_png");
  m.stage<RenderPng>();
  m.stage<RenderRobotPng>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
