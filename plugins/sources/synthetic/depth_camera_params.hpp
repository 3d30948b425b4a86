// depth_camera_params.hpp — the parameters every ray-cast depth camera source declares alike
// (width, height, fx, fy, cx, cy, noise, depth_resolution, max_range) and their reading into
// depth_camera.hpp's PinholeCamera and DepthModel. Part of plexus_depth_camera.
//
//   ContractBuilder b("my_scene", StageKind::source);
//   add_depth_camera_params(b);                       // in the contract, in this order
//   b.check(plexus::check_by_throwing(&camera_of));   // principal point inside the image
//   const PinholeCamera camera = camera_of(params);   // in configure()
//   const DepthModel depth = depth_model_of(params);  // + "seed", and "dropout" when declared
#pragma once

#include "depth_camera.hpp"
#include "plexus/contract.hpp"
#include "plexus/params.hpp"

namespace plexus::sources {

ContractBuilder& add_depth_camera_params(ContractBuilder& builder);

// Throws plexus::ParamError on cx or cy when the principal point lies outside the image.
PinholeCamera camera_of(const Params& params);

// noise, depth_resolution, max_range, seed; dropout when the stage declares it (else 0).
DepthModel depth_model_of(const Params& params);

}  // namespace plexus::sources
