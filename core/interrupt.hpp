#pragma once
// What a SIGINT or SIGTERM does outside the flyby's own checkpointing loop: every
// temporary file still being written is unlinked, one line says which stage was
// interrupted, and the process then dies of the same signal (exit status 128 + N), so
// a killed run leaves neither a temporary nor a silent exit (docs/artifacts.md "Faults").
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
// Copyable paths up to 4000 bytes; at most 64 at once (more are simply not covered).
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
};

}  // namespace tidalfrag
