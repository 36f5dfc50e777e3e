#include "core/subprocess.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/artifact.hpp"
#include "core/interrupt.hpp"
#include "core/safe_file.hpp"

extern char** environ;

namespace tidalfrag {

ProgramResult run_program(const std::vector<std::string>& argv, const std::filesystem::path& log_path) {
  ProgramResult result;
  if (argv.empty() || argv[0].empty() || argv[0][0] != '/') {
    result.error = "internal: run_program needs an absolute program path";
    return result;
  }
  TemporaryFile log;
  try {
    log = create_temporary(log_path);
  } catch (const ArtifactWriteError& e) {
    result.error = e.what();
    return result;
  }
  TemporaryGuard guard(log.path);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log.fd, 1);  // dup2 clears FD_CLOEXEC on the copy
  posix_spawn_file_actions_adddup2(&actions, log.fd, 2);
  // The child leads a process group of its own, so an interrupt ends it and whatever it
  // started (kill(-pgid)); it starts with SIGINT and SIGTERM at their defaults and
  // unblocked, even where this process was started with them ignored (`cmd &`).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, interrupts;
  sigemptyset(&none);
  sigemptyset(&interrupts);
  sigaddset(&interrupts, SIGINT);
  sigaddset(&interrupts, SIGTERM);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &interrupts);
  // Held on this thread until the child is registered: a signal in between would
  // otherwise leave it running.
  sigset_t before;
  ::pthread_sigmask(SIG_BLOCK, &interrupts, &before);
  pid_t pid = -1;
  const int spawn_error = ::posix_spawn(&pid, argv[0].c_str(), &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawn_error != 0) {
    ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
    ::close(log.fd);
    ::unlink(log.path.c_str());
    result.error = "cannot run " + argv[0] + ": " + std::strerror(spawn_error);
    return result;
  }
  ChildGuard child(pid);  // a SIGINT/SIGTERM now ends it first (core/interrupt.hpp)
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  // Wait for its exit without reaping it, so its PID cannot be reused while the
  // handler may still signal it; then reap.
  siginfo_t exited {};
  while (::waitid(P_PID, static_cast<id_t>(pid), &exited, WEXITED | WNOWAIT) < 0) {
    if (errno != EINTR) {
      result.error = "cannot wait for " + argv[0] + ": " + std::strerror(errno);
      child.release();
      ::close(log.fd);
      ::unlink(log.path.c_str());
      return result;
    }
  }
  child.release();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // Whatever it left half-written (it failed or was killed from outside): removed now.
  remove_recorded_temporaries_of(pid);
  result.started = true;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  ::close(log.fd);
  if (::rename(log.path.c_str(), log_path.c_str()) != 0) {
    result.error = "cannot rename " + log.path.string() + " to " + log_path.string() + ": " + std::strerror(errno);
    ::unlink(log.path.c_str());
  }
  return result;
}

ProgramOutput capture_program(const std::vector<std::string>& argv) {
  ProgramOutput out;
  std::error_code ec;
  const std::filesystem::path log =
      std::filesystem::temp_directory_path(ec) / ("tidalfrag_capture_" + std::to_string(::getpid()) + ".log");
  out.result = run_program(argv, log);
  std::ifstream in(log, std::ios::binary);
  out.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::filesystem::remove(log, ec);
  return out;
}

}  // namespace tidalfrag
