#include "pipeline/run_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include "core/safe_file.hpp"
#include "core/version.hpp"

namespace tidalfrag::pipeline {

namespace {
int open_run_log(const std::filesystem::path& output_dir) {
  return open_file_of_own(output_dir / "run.log", O_WRONLY | O_APPEND, "run log");
}
}  // namespace

RunLog::RunLog(const std::filesystem::path& output_dir, const std::string& scene_file)
    : fd_(open_run_log(output_dir)), capture_(fd_) {
  capture_.record("run", std::string(kSoftwareName) + " " + kSoftwareVersion + " (" + kGitCommit + "), scene " + scene_file);
}

RunLog::~RunLog() {
  if (fd_ >= 0) ::close(fd_);
}

void RunLog::record_error(const std::string& message) { capture_.record("error", message); }

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += (out.empty() ? "" : "\n") + line;
  return out;
}

}  // namespace tidalfrag::pipeline
