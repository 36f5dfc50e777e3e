#pragma once
// What a SIGINT or SIGTERM does outside the flyby's own checkpointing loop: the helper
// programs still running (plot scripts) are ended and waited for, every temporary file
// still being written and every scratch folder is removed, one line says which stage
// was interrupted, and the process then dies of the same signal (exit status 128 + N),
// so a killed run leaves neither a process, a temporary nor a silent exit
// (docs/artifacts.md "Faults").
#include <sys/types.h>

#include <filesystem>
#include <string>

namespace tidalfrag {

// Installs the handler for SIGINT and SIGTERM (idempotent). The command line calls it
// once at start; a stage that stops at a safe point of its own (the flyby, which writes
// a checkpoint) holds the signals with an InterruptDeferral meanwhile.
void install_interrupt_cleanup();

// For its lifetime, SIGINT and SIGTERM are only recorded, so a loop can finish its step
// and stop where it chooses (pending() says which arrived, 0 for none); the handlers
// installed before (the cleanup above) are back once it ends. One at a time.
class InterruptDeferral {
 public:
  InterruptDeferral();
  ~InterruptDeferral();
  InterruptDeferral(const InterruptDeferral&) = delete;
  InterruptDeferral& operator=(const InterruptDeferral&) = delete;
  int pending() const;
};

// The stage named in the interruption message ("" for none).
void set_interrupted_stage(const std::string& stage);

// A temporary that the handler removes if a signal arrives while it is registered.
// Any path the kernel accepts (up to PATH_MAX bytes); at most 64 at once. One that
// cannot be registered (65 at once) is counted, and the handler's message then says
// that temporaries may be left instead of claiming nothing was.
class TemporaryGuard {
 public:
  TemporaryGuard() = default;
  explicit TemporaryGuard(const std::filesystem::path& path);
  ~TemporaryGuard();
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;
  TemporaryGuard(TemporaryGuard&& other) noexcept;
  TemporaryGuard& operator=(TemporaryGuard&& other) noexcept;
  void release();  // committed or removed: no longer the handler's business

 private:
  int slot_ = -1;
  bool uncovered_ = false;
};

// A scratch folder (validate's expanded sweep scenes) that the handler removes with
// its contents, down to 4 levels of subfolders, if a signal arrives while it is
// registered. Links inside are removed, never followed. At most 8 at once.
class ScratchFolderGuard {
 public:
  explicit ScratchFolderGuard(const std::filesystem::path& path);
  ~ScratchFolderGuard();
  ScratchFolderGuard(const ScratchFolderGuard&) = delete;
  ScratchFolderGuard& operator=(const ScratchFolderGuard&) = delete;
  void release();

 private:
  int slot_ = -1;
  bool uncovered_ = false;
};

// A child process that leads its own process group (run_program starts it so) and that
// the handler ends before this process dies: the signal is forwarded to the group, the
// child gets 2 s to exit, then the group is killed (SIGKILL); the child is reaped and
// the temporaries it recorded are removed (remove_recorded_temporaries_of in
// core/safe_file.hpp). Release it once the child has exited but before it is reaped
// (waitid with WNOWAIT), so its PID cannot have been reused. At most 8 at once.
class ChildGuard {
 public:
  explicit ChildGuard(pid_t pid);
  ~ChildGuard();
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;
  void release();

 private:
  int slot_ = -1;
  bool uncovered_ = false;
};

}  // namespace tidalfrag
