#pragma once
// Running a helper program (plot scripts, h5dump, git) without a shell: the arguments go to
// execve(2) as they are, so quotes, `;`, `$(...)` or backticks in a path are just
// characters of that path.
#include <filesystem>
#include <string>
#include <vector>

namespace tidalfrag {

struct ProgramResult {
  bool started = false;  // false: the program could not be run (message in `error`)
  int exit_code = -1;    // its exit status; 128 + N when killed by signal N
  std::string error;
};

// Runs argv[0] (an absolute path; no PATH search) with argv, stdin from /dev/null,
// stdout and stderr into a fresh temporary beside `log_path` that is renamed onto it
// when the program ends (a symlink at log_path is replaced, never written through).
// Waits for the program to finish. The program leads a process group of its own, and a
// SIGINT or SIGTERM meanwhile ends it and its group before this process dies
// (core/interrupt.hpp ChildGuard); temporaries it recorded and left are removed.
ProgramResult run_program(const std::vector<std::string>& argv, const std::filesystem::path& log_path);

// The same, returning what the program wrote (stdout and stderr together) instead of
// keeping a log file.
struct ProgramOutput {
  ProgramResult result;
  std::string output;
};
ProgramOutput capture_program(const std::vector<std::string>& argv);

}  // namespace tidalfrag
