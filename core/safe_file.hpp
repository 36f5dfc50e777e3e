#pragma once
// Creating files in an output directory another user may write to (a shared or
// world-writable folder): nothing is ever opened through a symbolic link, temporaries
// get unpredictable names and are created exclusively, and a file appears under its
// final name only by an atomic rename (docs/artifacts.md "Faults").
#include <limits.h>
#include <sys/types.h>

#include <filesystem>
#include <string>

namespace tidalfrag {

// `n` hex digits from the kernel's random source (getrandom(2)).
std::string random_hex(std::size_t n);

// A temporary beside `final_path`: "<final_path>.tmp~tidalfrag-<pid>-<16 random hex
// digits>" (a form no user would choose; python/tidalfrag/safe_write.py makes the same),
// created with O_CREAT | O_EXCL | O_NOFOLLOW, so a file or symlink planted under a
// guessed name makes the creation retry with another name instead of writing through it.
// While a TemporaryRecord is open, a name below its directory is recorded when drawn.
struct TemporaryFile {
  int fd = -1;
  std::filesystem::path path;
};
// Throws ArtifactWriteError (exit 1) when no temporary can be created.
TemporaryFile create_temporary(const std::filesystem::path& final_path);
// The name create_temporary() would give, with the random part already drawn.
std::filesystem::path temporary_name(const std::filesystem::path& final_path);

// Writes `content` to a fresh temporary, syncs it and renames it over `final_path`
// (a symlink at final_path is replaced, never followed). On any failure the temporary
// is removed, final_path is untouched, and ArtifactWriteError names the file and cause.
void replace_file_atomically(const std::filesystem::path& final_path, const std::string& content);

// The bytes a temporary's name adds to its target's (the suffix above, PID at its longest).
std::size_t temporary_suffix_bytes();
// The message of a write refused for ENAMETOOLONG: the lengths and the limits.
std::string path_too_long_message(const std::filesystem::path& final_path);
// The longest path a run writes below its output folder, a temporary's name included:
// "/flyby_checkpoint/" and a name of NAME_MAX bytes (every name, with its temporary's
// suffix, must fit NAME_MAX anyway).
constexpr std::size_t kBytesBelowOutputFolder = 1 + 16 + 1 + NAME_MAX;
// Before anything is written into `dir`: throws InputError (exit 2) when `dir` is so
// long a path that a file `below_bytes` bytes below it would pass PATH_MAX, or a name
// in it passes NAME_MAX.
void check_path_length(const std::filesystem::path& dir, std::size_t below_bytes = kBytesBelowOutputFolder);

// The PID in a temporary's name ("x.h5.tmp~tidalfrag-1234-0a1b2c3d4e5f6789"), or 0 when
// `file_name` is not of that form (older "x.h5.tmp-1234" names are not: a user may
// have chosen them).
pid_t temporary_owner(const std::string& file_name);

// The record of the temporaries this program made in an output directory,
// <dir>/.tidalfrag.temporaries: one path relative to <dir> a line, written before the
// temporary is created (by this process, and by the plot scripts it starts, which find
// the record through TIDALFRAG_TEMPORARY_RECORD). Leftover cleanup removes only what is
// both recorded and of the temporary form, so no file of the user's is ever deleted.
// Open it holding the directory's lock; one is active at a time.
// Async-signal-safe (no lock, no allocation): removes the temporaries the open record
// lists whose names carry `pid` as their owner. For a child that has exited (a plot
// script ended by a signal), so nothing it was writing is left; the interrupt handler
// calls it for every child it ended (core/interrupt.hpp ChildGuard).
void remove_recorded_temporaries_of(pid_t pid) noexcept;

class TemporaryRecord {
 public:
  // Throws UsageError when the record is a link or has other hard links (planted).
  explicit TemporaryRecord(const std::filesystem::path& dir);
  ~TemporaryRecord();
  TemporaryRecord(const TemporaryRecord&) = delete;
  TemporaryRecord& operator=(const TemporaryRecord&) = delete;
  static std::filesystem::path record_path(const std::filesystem::path& dir);

  // Removes the temporaries earlier runs recorded whose owner process has exited and
  // that are still regular files or links (unlink never follows); forgets entries that
  // are gone. Returns how many were removed.
  std::size_t remove_leftovers();

 private:
  std::filesystem::path dir_;
  int fd_ = -1;
};

// Opens `path` (created 0644 when absent) with `flags` | O_CREAT | O_NOFOLLOW | O_CLOEXEC,
// for a file a run keeps in a shared folder (the lock, the temporaries' record). Throws
// InputError (exit 2) naming `what` when it is a link, not a regular file, or has other
// hard links: another user may have planted it pointing at a file of the victim's.
int open_file_of_own(const std::filesystem::path& path, int flags, const std::string& what);

// mkdir -p that refuses to pass through a symlinked directory component below `base`
// (`base` itself is the user's choice and may be a link). Throws ArtifactWriteError.
void create_directories_no_symlinks(const std::filesystem::path& base, const std::filesystem::path& relative);

}  // namespace tidalfrag
