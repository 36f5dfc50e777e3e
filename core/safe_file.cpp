#include "core/safe_file.hpp"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "core/artifact.hpp"
#include "core/input_error.hpp"
#include "core/interrupt.hpp"

namespace tidalfrag {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTemporaryMark = ".tmp~tidalfrag-";
constexpr std::size_t kRandomDigits = 16;
constexpr const char* kRecordEnvironment = "TIDALFRAG_TEMPORARY_RECORD";
constexpr std::size_t kRecordMaxBytes = 4u << 20;  // a record longer than this was not written by us

// The open record, if any: temporaries drawn below its directory are listed there.
std::mutex record_mutex;
fs::path record_dir;
int record_fd = -1;
// The same for the signal handler, which may neither lock nor allocate.
std::atomic<int> record_fd_for_signal{-1};
char record_dir_for_signal[PATH_MAX];

// The PID in a temporary's file name of `n` bytes, 0 when it is not of that form.
// Async-signal-safe.
pid_t owner_in_name(const char* name, std::size_t n) {
  const std::size_t mark = std::strlen(kTemporaryMark);
  if (n < mark + 2 + kRandomDigits) return 0;
  // The mark is the last one in the name: the random part has no '~'.
  std::size_t at = n;
  for (std::size_t i = n - mark + 1; i-- > 0;)
    if (std::memcmp(name + i, kTemporaryMark, mark) == 0) {
      at = i;
      break;
    }
  if (at == n || at == 0) return 0;
  std::size_t i = at + mark;
  const std::size_t digits_start = i;
  long pid = 0;
  while (i < n && name[i] >= '0' && name[i] <= '9') pid = pid * 10 + (name[i++] - '0');
  if (i == digits_start || i - digits_start > 9 || i >= n || name[i] != '-') return 0;
  ++i;
  if (n - i != kRandomDigits) return 0;
  for (; i < n; ++i) {
    const char c = name[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'))) return 0;
  }
  return static_cast<pid_t>(pid);
}

// One line of the record: unlinked when it stays below the record's folder and its
// file name is a temporary of `pid`'s. Async-signal-safe.
void remove_entry_of(const char* entry, std::size_t n, pid_t pid) {
  if (n == 0 || entry[0] == '/') return;
  for (std::size_t i = 0; i + 1 < n; ++i)  // no ".." component
    if (entry[i] == '.' && entry[i + 1] == '.' && (i == 0 || entry[i - 1] == '/') && (i + 2 == n || entry[i + 2] == '/'))
      return;
  std::size_t base = n;
  while (base > 0 && entry[base - 1] != '/') --base;
  if (owner_in_name(entry + base, n - base) != pid) return;
  char full[PATH_MAX];
  const std::size_t d = std::strlen(record_dir_for_signal);
  if (d == 0 || d + 1 + n >= sizeof full) return;
  std::memcpy(full, record_dir_for_signal, d);
  full[d] = '/';
  std::memcpy(full + d + 1, entry, n);
  full[d + 1 + n] = 0;
  struct stat st {};
  if (::lstat(full, &st) == 0 && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) ::unlink(full);
}

// Appends `temporary` (relative to the record's directory) before it is created, so a
// run killed at any point leaves nothing unrecorded. A failed append only means the
// file, if left behind, is never removed: the safe side.
void record_temporary(const fs::path& temporary) {
  std::lock_guard<std::mutex> hold(record_mutex);
  if (record_fd < 0) return;
  std::error_code ec;
  const fs::path relative = fs::absolute(temporary, ec).lexically_normal().lexically_relative(record_dir);
  const std::string line = relative.string();
  if (ec || line.empty() || line.rfind("..", 0) == 0 || line.find('\n') != std::string::npos) return;
  const std::string entry = line + "\n";
  ssize_t written = ::write(record_fd, entry.data(), entry.size());  // O_APPEND: one write, one line
  (void)written;
}

}  // namespace

std::string random_hex(std::size_t n) {
  std::string out;
  static const char digits[] = "0123456789abcdef";
  while (out.size() < n) {
    unsigned char buf[32];
    ssize_t got = ::getrandom(buf, sizeof buf, 0);
    if (got <= 0) {
      if (errno == EINTR) continue;
      throw ArtifactWriteError(std::string("cannot draw random bytes for a temporary name: ") + std::strerror(errno));
    }
    for (ssize_t i = 0; i < got && out.size() < n; ++i) out += digits[buf[i] & 15];
  }
  return out;
}

fs::path temporary_name(const fs::path& final_path) {
  fs::path p = final_path;
  p += kTemporaryMark + std::to_string(::getpid()) + "-" + random_hex(kRandomDigits);
  record_temporary(p);
  return p;
}

TemporaryFile create_temporary(const fs::path& final_path) {
  int last_error = 0;
  for (int attempt = 0; attempt < 16; ++attempt) {
    TemporaryFile t;
    t.path = temporary_name(final_path);
    t.fd = ::open(t.path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (t.fd >= 0) return t;
    last_error = errno;
    if (last_error != EEXIST) break;  // a name taken (or planted): draw another
  }
  if (last_error == ENAMETOOLONG) throw ArtifactWriteError(path_too_long_message(final_path));
  throw ArtifactWriteError("cannot create a temporary file beside " + final_path.string() + ": " +
                           std::strerror(last_error) + " (is the directory writable?)");
}

void replace_file_atomically(const fs::path& final_path, const std::string& content) {
  TemporaryFile t = create_temporary(final_path);
  TemporaryGuard guard(t.path);  // a SIGINT/SIGTERM removes it
  auto fail = [&](const std::string& what, int err) {
    ::close(t.fd);
    ::unlink(t.path.c_str());
    throw ArtifactWriteError("cannot write " + t.path.string() + ": " + what + ": " + std::strerror(err) +
                             (err == ENOSPC || err == EDQUOT || err == EFBIG ? " (disk full or out of quota?)" : ""));
  };
  std::size_t done = 0;
  while (done < content.size()) {
    ssize_t n = ::write(t.fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(t.fd) != 0) fail("sync", errno);
  if (::close(t.fd) != 0) {
    const int err = errno;
    ::unlink(t.path.c_str());
    throw ArtifactWriteError("cannot write " + t.path.string() + ": close: " + std::strerror(err));
  }
  if (::rename(t.path.c_str(), final_path.c_str()) != 0) {
    const int err = errno;
    ::unlink(t.path.c_str());
    throw ArtifactWriteError("cannot rename " + t.path.string() + " to " + final_path.string() + ": " +
                             std::strerror(err));
  }
}

pid_t temporary_owner(const std::string& file_name) { return owner_in_name(file_name.data(), file_name.size()); }

std::size_t temporary_suffix_bytes() {
  // ".tmp~tidalfrag-" + the PID (at most 7 digits on Linux, pid_max <= 2^22; 10 allowed)
  // + "-" + the random digits.
  return std::strlen(kTemporaryMark) + 10 + 1 + kRandomDigits;
}

std::string path_too_long_message(const fs::path& final_path) {
  std::size_t longest_name = 0;
  for (const auto& part : final_path) longest_name = std::max(longest_name, part.native().size());
  const std::size_t suffix = temporary_suffix_bytes();
  return "cannot write " + final_path.string() + ": the path is too long (" +
         std::to_string(final_path.native().size()) + " bytes, its longest name " + std::to_string(longest_name) +
         " bytes; with the " + std::to_string(suffix) + "-byte temporary suffix it must stay below PATH_MAX = " +
         std::to_string(PATH_MAX) + " bytes and NAME_MAX = " + std::to_string(NAME_MAX) +
         " bytes a name); nothing was written: choose a shorter output_dir or scene name";
}

void check_path_length(const fs::path& dir, std::size_t below_bytes) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(dir, ec);
  const std::size_t length = (ec ? dir : absolute).native().size();
  const std::size_t limit = PATH_MAX - 1 - below_bytes;
  if (length > limit)
    throw InputError("the output folder " + dir.string() + " is too long a path (" + std::to_string(length) +
                     " bytes; at most " + std::to_string(limit) + " bytes leave room below PATH_MAX = " +
                     std::to_string(PATH_MAX) + " for the " + std::to_string(below_bytes) +
                     " bytes of the files written in it, their temporaries' names included); nothing was "
                     "written: choose a shorter output_dir (or --out)");
  std::size_t longest_name = 0;
  for (const auto& part : dir) longest_name = std::max(longest_name, part.native().size());
  if (longest_name > NAME_MAX)
    throw InputError("the output folder " + dir.string() + " has a name of " + std::to_string(longest_name) +
                     " bytes, more than NAME_MAX = " + std::to_string(NAME_MAX) +
                     "; nothing was written: choose a shorter output_dir (or --out)");
}

void remove_recorded_temporaries_of(pid_t pid) noexcept {
  const int fd = record_fd_for_signal.load();
  if (fd < 0 || pid <= 0) return;
  char chunk[8192];
  char line[PATH_MAX];
  std::size_t length = 0;
  bool overlong = false;
  for (off_t at = 0; at < static_cast<off_t>(kRecordMaxBytes);) {
    const ssize_t n = ::pread(fd, chunk, sizeof chunk, at);
    if (n <= 0) break;
    at += n;
    for (ssize_t i = 0; i < n; ++i) {
      if (chunk[i] == '\n') {
        if (!overlong) remove_entry_of(line, length, pid);
        length = 0;
        overlong = false;
      } else if (length + 1 < sizeof line) {
        line[length++] = chunk[i];
      } else {
        overlong = true;
      }
    }
  }
}

int open_file_of_own(const fs::path& path, int flags, const std::string& what) {
  const int fd = ::open(path.c_str(), flags | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == ELOOP)
      throw InputError("the " + what + " " + path.string() + " is a symbolic link; tidalfrag never writes through "
                       "links in an output directory (remove it, or write elsewhere with --out)");
    throw InputError("cannot open the " + what + " " + path.string() + ": " + std::strerror(err) +
                     "; is the output directory writable?");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
    ::close(fd);
    throw InputError("the " + what + " " + path.string() + " is not a plain file of its own (" +
                     (S_ISREG(st.st_mode) ? "it has other hard links" : "not a regular file") +
                     "); remove it, or write elsewhere with --out");
  }
  return fd;
}

fs::path TemporaryRecord::record_path(const fs::path& dir) { return dir / ".tidalfrag.temporaries"; }

TemporaryRecord::TemporaryRecord(const fs::path& dir) {
  std::error_code ec;
  dir_ = fs::absolute(dir, ec).lexically_normal();
  const fs::path path = record_path(dir_);
  fd_ = open_file_of_own(path, O_RDWR | O_APPEND, "record of temporaries");
  std::lock_guard<std::mutex> hold(record_mutex);
  if (record_fd >= 0) {  // a programming error: records do not nest
    ::close(fd_);
    fd_ = -1;
    throw std::logic_error("a second TemporaryRecord opened while one is active");
  }
  record_dir = dir_;
  record_fd = fd_;
  const std::string& dir_text = dir_.native();
  const std::size_t n = std::min(dir_text.size(), sizeof record_dir_for_signal - 1);
  std::memcpy(record_dir_for_signal, dir_text.data(), n);
  record_dir_for_signal[n] = 0;
  record_fd_for_signal.store(fd_);
  ::setenv(kRecordEnvironment, path.c_str(), 1);  // for the scripts this run starts
}

TemporaryRecord::~TemporaryRecord() {
  std::lock_guard<std::mutex> hold(record_mutex);
  if (record_fd == fd_) {
    record_fd_for_signal.store(-1);
    record_fd = -1;
    record_dir.clear();
    ::unsetenv(kRecordEnvironment);
  }
  if (fd_ >= 0) ::close(fd_);
}

namespace {

// The record's lines, at most kRecordMaxBytes of them.
std::vector<std::string> record_entries(int fd) {
  std::string text;
  char buf[65536];
  for (off_t at = 0; text.size() < kRecordMaxBytes;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    if (end > start) lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

enum class Leftover { removed, kept, gone };

// One recorded entry: removed only when it stays inside `dir`, has the temporary form,
// its owner has exited, and it is a regular file or a link (never a directory).
Leftover remove_if_leftover(const fs::path& dir, const std::string& entry) {
  const fs::path relative = fs::path(entry).lexically_normal();
  if (relative.is_absolute() || relative.empty() || *relative.begin() == "..") return Leftover::gone;
  const pid_t pid = temporary_owner(relative.filename().string());
  if (pid <= 0) return Leftover::gone;  // not a name this program makes: never touched
  const fs::path path = dir / relative;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return Leftover::gone;
  if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) return Leftover::kept;  // its owner may still write it
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) return Leftover::gone;
  return ::unlink(path.c_str()) == 0 ? Leftover::removed : Leftover::kept;
}

}  // namespace

std::size_t TemporaryRecord::remove_leftovers() {
  std::size_t removed = 0;
  std::string kept;
  for (const std::string& entry : record_entries(fd_)) {
    const Leftover outcome = remove_if_leftover(dir_, entry);
    if (outcome == Leftover::removed) ++removed;
    if (outcome == Leftover::kept) kept += entry + "\n";
  }
  // Only the entries still to be watched stay (O_APPEND writes go to the new end).
  if (::ftruncate(fd_, 0) == 0 && !kept.empty()) {
    ssize_t written = ::write(fd_, kept.data(), kept.size());
    (void)written;
  }
  return removed;
}

void create_directories_no_symlinks(const fs::path& base, const fs::path& relative) {
  fs::path current = base;
  for (const auto& part : relative) {
    if (part.empty() || part == ".") continue;
    if (part == "..") throw ArtifactWriteError("refusing to create " + (base / relative).string() + ": '..' in the path");
    current /= part;
    struct stat st {};
    if (::lstat(current.c_str(), &st) == 0) {
      if (S_ISLNK(st.st_mode))
        throw ArtifactWriteError("refusing to write below " + current.string() +
                                 ": it is a symbolic link (remove it; tidalfrag never writes through links)");
      if (!S_ISDIR(st.st_mode))
        throw ArtifactWriteError("cannot create directory " + current.string() + ": a file of that name exists");
      continue;
    }
    if (::mkdir(current.c_str(), 0755) != 0 && errno != EEXIST)
      throw ArtifactWriteError("cannot create directory " + current.string() + ": " + std::strerror(errno));
  }
}

}  // namespace tidalfrag
