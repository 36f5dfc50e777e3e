#pragma once
// <output_dir>/run.log: what every run into the folder said, appended, as LAMMPS keeps
// log.lammps. Each run starts with a header line (time, version, scene); every log line
// of the run follows with its time, whatever the console level (-q included), and the
// progress lines at their interval. The file is opened as the folder's own (never
// through a planted link, core/safe_file.hpp); a full disk loses log lines, not the run.
#include <filesystem>
#include <string>
#include <vector>

#include "core/log.hpp"

namespace tidalfrag::pipeline {

class RunLog {
 public:
  RunLog(const std::filesystem::path& output_dir, const std::string& scene_file);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
  // A line the logger never saw: the error that stops the run, before it propagates.
  void record_error(const std::string& message);

 private:
  int fd_ = -1;
  log::Capture capture_;
};

// The lines joined with '\n' (a stage's warnings, as one root attribute of its artifact).
std::string join_lines(const std::vector<std::string>& lines);

}  // namespace tidalfrag::pipeline
