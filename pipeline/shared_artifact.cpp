#include "pipeline/shared_artifact.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/artifact.hpp"
#include "core/safe_file.hpp"

namespace tidalfrag::pipeline {

void link_artifact(const std::filesystem::path& source, const std::filesystem::path& target) {
  const std::filesystem::path temporary = temporary_name(target);  // recorded: a kill leaves nothing unknown
  if (::link(source.c_str(), temporary.c_str()) == 0) {
    if (::rename(temporary.c_str(), target.c_str()) == 0) return;
    const int err = errno;
    ::unlink(temporary.c_str());
    throw ArtifactWriteError("cannot rename " + temporary.string() + " to " + target.string() + ": " +
                             std::strerror(err));
  }
  // No hard link here (EXDEV, EPERM, a FAT file system): the bytes, atomically.
  std::ifstream in(source, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw ArtifactWriteError("cannot read " + source.string() + " to copy it to " + target.string());
  replace_file_atomically(target, bytes.str());
}

}  // namespace tidalfrag::pipeline
