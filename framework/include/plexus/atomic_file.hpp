// plexus/atomic_file.hpp — writing a file so that it is complete or absent.
//
//   plexus::write_file_atomically(dir / "frame_000012.pcd", buffer.data(), buffer.size(),
//                                 "segments_pcd");
//
// The bytes go to a hidden temporary beside the file, which is then renamed over it: a reader
// (or a crash) never sees half a file. Errors are plexus::Error naming `who`, the file and
// the system's reason; the temporary is removed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace plexus {

void write_file_atomically(const std::filesystem::path& file, const void* data,
                           std::size_t size, const std::string& who);

}  // namespace plexus
