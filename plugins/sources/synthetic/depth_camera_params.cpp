// depth_camera_params.cpp — the depth camera's parameters (depth_camera_params.hpp).
#include "depth_camera_params.hpp"

#include <sstream>

#include "plexus/error.hpp"

namespace plexus::sources {
namespace {

// A principal point off the image is accepted by the contract's types but makes no camera.
void require_inside_image(const char* param, double value, int pixels) {
  if (value >= 0.0 && value <= pixels - 1.0) return;
  std::ostringstream message;
  message << "principal point " << param << " = " << value
          << " px lies outside the image (0 to " << pixels - 1 << " px)";
  throw ParamError(param, message.str());
}

}  // namespace

ContractBuilder& add_depth_camera_params(ContractBuilder& builder) {
  const PinholeCamera camera;
  const DepthModel depth;
  return builder
      .param(ParamSpec::integer("width", camera.width).range(1, 8192).unit("px"))
      .param(ParamSpec::integer("height", camera.height).range(1, 8192).unit("px"))
      .param(ParamSpec::real("fx", camera.fx).unit("px").at_least(1e-3).doc("focal length"))
      .param(ParamSpec::real("fy", camera.fy).unit("px").at_least(1e-3).doc("focal length"))
      .param(ParamSpec::real("cx").unit("px").doc("principal point; default (width - 1) / 2"))
      .param(ParamSpec::real("cy").unit("px").doc("principal point; default (height - 1) / 2"))
      .param(ParamSpec::real("noise", depth.noise_k).unit("1/m").range(0.0, 1.0)
                 .doc("k in the depth noise sigma = k z^2; 0 = exact depth"))
      .param(ParamSpec::real("depth_resolution", depth.resolution).unit("m").range(0.0, 1.0)
                 .doc("z is rounded to multiples of this; 0 = no rounding"))
      .param(ParamSpec::real("max_range", depth.max_range).unit("m").at_least(1e-3)
                 .doc("hits deeper than this are NaN"));
}

PinholeCamera camera_of(const Params& p) {
  PinholeCamera camera;
  camera.width = static_cast<int>(p.integer("width"));
  camera.height = static_cast<int>(p.integer("height"));
  camera.fx = p.real("fx");
  camera.fy = p.real("fy");
  camera.cx = p.has("cx") ? p.real("cx") : (camera.width - 1) / 2.0;
  camera.cy = p.has("cy") ? p.real("cy") : (camera.height - 1) / 2.0;
  require_inside_image("cx", camera.cx, camera.width);
  require_inside_image("cy", camera.cy, camera.height);
  return camera;
}

DepthModel depth_model_of(const Params& p) {
  DepthModel depth;
  depth.noise_k = p.real("noise");
  depth.resolution = p.real("depth_resolution");
  depth.max_range = p.real("max_range");
  depth.seed = static_cast<std::uint64_t>(p.integer("seed"));
  if (p.has("dropout")) depth.dropout = p.real("dropout");
  return depth;
}

}  // namespace plexus::sources
