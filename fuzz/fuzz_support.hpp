#pragma once
// Shared by the fuzz targets: the targets hand their input to code that reads files
// (the scene loader, the artifact reader) exactly as `tidalfrag validate` / `info` do,
// so each input is written to one scratch file per process first.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace tidalfrag::fuzz {

// A path under $TMPDIR unique to this process; the file is removed at exit.
inline const std::string& scratch_file(const std::string& name) {
  static const std::string path = [&] {
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                ("tidalfrag_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::path(path).parent_path(), ec);
    }
  } cleanup;
  return path;
}

inline void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();  // the harness itself is broken, not the code under test
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

}  // namespace tidalfrag::fuzz
