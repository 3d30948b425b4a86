// Whole-or-nothing file writes: a temporary beside the file, then rename.
#include "plexus/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "plexus/error.hpp"

namespace plexus {

void write_file_atomically(const std::filesystem::path& file, const void* data,
                           std::size_t size, const std::string& who) {
  const std::filesystem::path temporary =
      file.parent_path() / ("." + file.filename().string() + ".tmp");
  std::FILE* f = std::fopen(temporary.c_str(), "wb");
  if (f == nullptr)
    throw Error(who + ": cannot create " + temporary.string() + ": " + std::strerror(errno));
  const bool written = std::fwrite(data, 1, size, f) == size;
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(temporary.c_str());
    throw Error(who + ": cannot write " + temporary.string() + ": " +
                std::strerror(written ? errno : write_errno));
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) {
    std::remove(temporary.c_str());
    throw Error(who + ": cannot rename " + temporary.string() + " to " + file.string() + ": " +
                error.message());
  }
}

}  // namespace plexus
