// plexus/frame_check.hpp — the run-time check that two inputs of a stage are in one frame.
//
//   plexus::require_same_frame(cloud->frame_id, skeleton->frame_id, "skeleton");
//
// Contracts declare the same need for validate (`.needs_same(property::frame, ...)`); this is
// its run-time half, for frames that were unknown before the run. An empty frame_id (a producer
// that does not say) is not compared.
#pragma once

#include <string>

#include "plexus/error.hpp"

namespace plexus {

// Throws plexus::Error naming both inputs and frames when `other_frame` (of input `other_port`)
// is not the frame of input 'cloud'.
inline void require_same_frame(const std::string& cloud_frame, const std::string& other_frame,
                               const char* other_port) {
  if (!cloud_frame.empty() && !other_frame.empty() && cloud_frame != other_frame)
    throw Error(std::string("input '") + other_port + "' is in frame '" + other_frame +
                "' but input 'cloud' is in frame '" + cloud_frame + "'");
}

}  // namespace plexus
