#include "core/artifact.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

#include "core/log.hpp"
#include "core/interrupt.hpp"
#include "core/safe_file.hpp"
#include "core/version.hpp"

namespace tidalfrag {

namespace {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  hid_t release() {
    hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

void silence_hdf5_errors() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No library shutdown at exit: after a write failure (full disk) HDF5 1.10.8 cannot
    // close the file, and its exit handler then crashes trying again (found by
    // tests/hardening cli.run_faults.disk_full). The OS closes the descriptors anyway.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw ArtifactError("HDF5: " + what);
  return id;
}

// What the HDF5 library found, from its error stack (printing is silenced): the
// innermost entry says where the problem was detected ("truncated file: eof = ...",
// "incorrect metadata checksum ...", "unable to read ...").
// A failed write(2) is reduced to its errno text ("File too large").
std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
        if (n == 0 && e && e->desc) *static_cast<std::string*>(data) = e->desc;
        return 0;
      },
      &detail);
  const std::string marker = "error message = '";
  auto at = detail.find(marker);
  if (at != std::string::npos) {
    auto end = detail.find('\'', at + marker.size());
    detail = detail.substr(at + marker.size(), end == std::string::npos ? std::string::npos : end - at - marker.size());
  }
  if (detail.size() > 200) detail = detail.substr(0, 200) + "...";
  return detail.empty() ? "HDF5 gave no reason" : detail;
}

std::string file_name_of(hid_t object) {
  ssize_t len = H5Fget_name(object, nullptr, 0);
  if (len <= 0) return "(unknown file)";
  std::string name(static_cast<std::size_t>(len), '\0');
  H5Fget_name(object, name.data(), static_cast<std::size_t>(len) + 1);
  return name;
}

// Writer failures (disk full, quota, I/O): the file named, what failed, why.
hid_t check_write(hid_t id, hid_t object, const std::string& what) {
  if (id < 0)
    throw ArtifactWriteError("cannot write " + file_name_of(object) + ": " + what + ": " + hdf5_error_detail() +
                             " (disk full or out of quota?)");
  return id;
}

// Reader failures: the file named, what could not be read, why, and what to do.
hid_t check_read(hid_t id, const std::filesystem::path& path, const std::string& what) {
  if (id < 0)
    throw ArtifactError(path.string() + ": cannot read " + what + ": " + hdf5_error_detail() +
                        " (the file is corrupted or truncated; rerun the stage that writes it)");
  return id;
}

// Whole-file checksum (docs/artifacts.md "Faults"). The first kUserBlockSize bytes of an
// artifact are an HDF5 user block, which HDF5 skips; commit() writes into it
//   "tidalfrag-checksum v1 <16 hex digits> <byte count>\n"
// for the bytes after it. The reader checks it before the HDF5 library parses anything:
// a truncated or damaged file is an error message, never a silent misread, and never a
// crash inside libhdf5 (whose global-heap reader does not survive every flipped byte).
constexpr std::size_t kUserBlockSize = 512;
constexpr const char* kChecksumMarker = "tidalfrag-checksum v1 ";

// 64-bit checksum of `length` bytes from `offset`: four multiply-xorshift lanes over
// 8-byte words (several GB/s), not cryptographic; it catches accidental damage.
bool file_checksum(int fd, std::uint64_t offset, std::uint64_t length, std::uint64_t& sum) {
  constexpr std::uint64_t kMul = 0x9E3779B97F4A7C15ULL;
  std::uint64_t lane[4] = {0x243F6A8885A308D3ULL, 0x13198A2E03707344ULL, 0xA4093822299F31D0ULL,
                           0x082EFA98EC4E6C89ULL};
  std::vector<unsigned char> buf(1 << 20);  // a multiple of 32: only the last block has a tail
  std::uint64_t done = 0;
  while (done < length) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), length - done));
    std::size_t got = 0;
    while (got < want) {
      ssize_t n = ::pread(fd, buf.data() + got, want - got, static_cast<off_t>(offset + done + got));
      if (n <= 0) return false;
      got += static_cast<std::size_t>(n);
    }
    std::size_t i = 0;
    for (; i + 32 <= want; i += 32)
      for (int k = 0; k < 4; ++k) {
        std::uint64_t w;
        std::memcpy(&w, buf.data() + i + 8 * k, 8);
        lane[k] = (lane[k] ^ w) * kMul;
        lane[k] ^= lane[k] >> 29;
      }
    for (; i < want; ++i) {
      lane[0] = (lane[0] ^ buf[i]) * kMul;
      lane[0] ^= lane[0] >> 29;
    }
    done += want;
  }
  sum = length;
  for (std::uint64_t l : lane) {
    sum = (sum ^ l) * kMul;
    sum ^= sum >> 32;
  }
  return true;
}

std::string hex64(std::uint64_t v) {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(v));
  return out;
}

// Writes the checksum block of a closed HDF5 file and syncs it to disk, through `fd`, a
// descriptor of the very file HDF5 created (never a reopen by name, which a swapped
// directory entry could redirect).
void seal_with_checksum(int fd, const std::filesystem::path& path) {
  auto fail = [&](const std::string& what) {
    throw ArtifactWriteError("cannot write " + path.string() + ": " + what + ": " + std::strerror(errno) +
                             " (disk full or out of quota?)");
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::uint64_t>(st.st_size) < kUserBlockSize) fail("size");
  const std::uint64_t length = static_cast<std::uint64_t>(st.st_size) - kUserBlockSize;
  std::uint64_t sum = 0;
  if (!file_checksum(fd, kUserBlockSize, length, sum)) fail("read back");
  const std::string header = kChecksumMarker + hex64(sum) + " " + std::to_string(length) + "\n";
  if (::pwrite(fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size()) || ::fsync(fd) != 0)
    fail("checksum block");
}

// Checks the checksum block; throws ArtifactError naming the file and the fault.
std::string verify_checksum(const std::filesystem::path& path, std::uintmax_t file_size) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ArtifactError(path.string() + ": cannot open: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  char header[kUserBlockSize] = {};
  const ssize_t got = ::pread(fd, header, sizeof header, 0);
  const std::string marker = kChecksumMarker;
  const bool has_marker = got >= static_cast<ssize_t>(marker.size()) && std::memcmp(header, kChecksumMarker, marker.size()) == 0;
  if (!has_marker) {
    static const char kHdf5Signature[] = "\x89HDF\r\n\x1a\n";
    const bool hdf5 = got >= 8 && std::memcmp(header, kHdf5Signature, 8) == 0;
    if (!hdf5)
      throw ArtifactError(path.string() + " is not a tidalfrag artifact (it does not start with a tidalfrag "
                                          "checksum block or an HDF5 signature)");
    // A plain HDF5 file (written by h5py or another program, or by a tidalfrag older
    // than the checksum): readable, but libhdf5 parses it unverified.
    static std::mutex warned_mutex;
    static std::set<std::string> warned;  // once per file and process
    std::lock_guard<std::mutex> lock(warned_mutex);
    if (warned.insert(std::filesystem::absolute(path).string()).second)
      log::warn(path.string() + " has no tidalfrag checksum block (written by another program or an older "
                                "tidalfrag): reading it unverified");
    // Its identity for the cache: the same checksum over every byte of the file.
    std::uint64_t whole = 0;
    if (!file_checksum(fd, 0, file_size, whole))
      throw ArtifactError(path.string() + ": cannot read the file: " + std::strerror(errno));
    return "plain:" + hex64(whole) + ":" + std::to_string(file_size);
  }
  unsigned long long stored = 0, length = 0;
  char newline = 0;
  std::string text(header + marker.size(), header + std::min<std::size_t>(static_cast<std::size_t>(got), 64));
  if (std::sscanf(text.c_str(), "%16llx %llu%c", &stored, &length, &newline) != 3 || newline != '\n')
    throw ArtifactError(path.string() + ": its checksum block is damaged (the file is corrupted; rerun the stage "
                                        "that writes it)");
  const std::uint64_t actual_length = file_size < kUserBlockSize ? 0 : file_size - kUserBlockSize;
  if (actual_length != length)
    throw ArtifactError(path.string() + (actual_length < length ? " is truncated" : " has extra bytes") + ": " +
                        std::to_string(file_size) + " bytes, the checksum block says " +
                        std::to_string(length + kUserBlockSize) + " (rerun the stage that writes it)");
  std::uint64_t sum = 0;
  if (!file_checksum(fd, kUserBlockSize, length, sum))
    throw ArtifactError(path.string() + ": cannot read the file: " + std::strerror(errno));
  if (sum != stored)
    throw ArtifactError(path.string() + " fails its checksum (stored " + hex64(stored) + ", computed " + hex64(sum) +
                        "): the file is corrupted; rerun the stage that writes it");
  return "v1:" + hex64(sum) + ":" + std::to_string(length);
}

Handle vl_string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "cannot copy string type"), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

std::string now_iso8601() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// True if every component of the path exists (H5Lexists needs that, one by one).
bool path_exists(hid_t file, const std::string& name) {
  std::string path = name;
  if (path.empty() || path == "/") return true;
  if (path[0] == '/') path = path.substr(1);
  std::string prefix;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '/')) {
    prefix += "/" + part;
    htri_t e = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
    if (e <= 0) return false;
  }
  return true;
}

Handle open_object(hid_t file, const std::string& object) {
  std::string name = object.empty() ? "/" : object;
  hid_t id = H5Oopen(file, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw ArtifactError("HDF5: no object '" + name + "'");
  return Handle(id, H5Oclose);
}

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle type = vl_string_type();
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle attr(check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create attribute " + name),
              H5Aclose);
  const char* data = value.c_str();
  check(H5Awrite(attr.get(), type.get(), &data), "cannot write attribute " + name);
}

template <typename T>
void write_numeric_attribute(hid_t obj, const std::string& name, hid_t type, T value) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle attr(check(H5Acreate2(obj, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create attribute " + name),
              H5Aclose);
  check(H5Awrite(attr.get(), type, &value), "cannot write attribute " + name);
}

}  // namespace

Matrix stack_columns(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& z) {
  if (y.size() != x.size() || z.size() != x.size()) throw ArtifactError("stack_columns: columns differ in length");
  Matrix m;
  m.rows = x.size();
  m.cols = 3;
  m.data.resize(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    m.data[3 * i] = x[i];
    m.data[3 * i + 1] = y[i];
    m.data[3 * i + 2] = z[i];
  }
  return m;
}

void unstack_columns(const Matrix& m, std::vector<double>& x, std::vector<double>& y,
                     std::vector<double>& z, const std::string& what) {
  if (m.cols != 3)
    throw ArtifactError("dataset " + what + " must be N x 3, found " + std::to_string(m.rows) + " x " +
                        std::to_string(m.cols));
  x.resize(m.rows);
  y.resize(m.rows);
  z.resize(m.rows);
  for (std::size_t i = 0; i < m.rows; ++i) {
    x[i] = m(i, 0);
    y[i] = m(i, 1);
    z[i] = m(i, 2);
  }
}

struct ArtifactWriter::Impl {
  Handle file;
  Handle link_plist;  // creates intermediate groups
  int fd = -1;        // a duplicate of HDF5's descriptor of the temporary, for the checksum
  TemporaryGuard guard;  // a SIGINT/SIGTERM removes the temporary (core/interrupt.hpp)
  ~Impl() {
    if (fd >= 0) ::close(fd);
  }
};

ArtifactWriter::ArtifactWriter(const std::filesystem::path& final_path, const Provenance& provenance)
    : impl_(std::make_unique<Impl>()), final_path_(final_path) {
  silence_hdf5_errors();
  if (final_path_.has_parent_path()) std::filesystem::create_directories(final_path_.parent_path());
  Handle fcpl(check(H5Pcreate(H5P_FILE_CREATE), "file create plist"), H5Pclose);
  check(H5Pset_userblock(fcpl.get(), kUserBlockSize), "user block");  // room for the checksum
  // An unpredictable name, created exclusively (H5F_ACC_EXCL is O_CREAT | O_EXCL, which
  // never follows a symlink): a file or link planted under a guessed name is not
  // written through; another name is drawn instead.
  hid_t f = -1;
  for (int attempt = 0; attempt < 8 && f < 0; ++attempt) {
    temp_path_ = temporary_name(final_path_);
    struct stat st {};
    const bool taken = ::lstat(temp_path_.c_str(), &st) == 0;
    f = H5Fcreate(temp_path_.c_str(), H5F_ACC_EXCL, fcpl.get(), H5P_DEFAULT);
    if (f >= 0 || taken) continue;  // created, or a name clash: draw another
    // Absent before, so a file there now is ours, created and then not written (a full
    // disk fails the superblock after the create): remove it, leave no empty temporary.
    if (::lstat(temp_path_.c_str(), &st) == 0) ::unlink(temp_path_.c_str());
    break;
  }
  if (f < 0) {
    const std::string detail = hdf5_error_detail();
    temp_path_.clear();  // nothing of ours is left
    const bool full = detail.find(std::strerror(ENOSPC)) != std::string::npos ||
                      detail.find(std::strerror(EDQUOT)) != std::string::npos;
    if (full)
      throw ArtifactWriteError("cannot write " + final_path_.string() + ": the disk is full or the quota is used up (" +
                               detail + "); free space there or write elsewhere with --out");
    throw ArtifactError("cannot create " + final_path_.string() + ".tmp~tidalfrag-*: " + detail +
                        " (is the directory writable?)");
  }
  impl_->file = Handle(f, H5Fclose);
  impl_->guard = TemporaryGuard(temp_path_);
  void* handle = nullptr;
  if (H5Fget_vfd_handle(f, H5P_DEFAULT, &handle) < 0 || !handle ||
      (impl_->fd = ::fcntl(*static_cast<int*>(handle), F_DUPFD_CLOEXEC, 0)) < 0) {
    impl_->file.reset();
    ::unlink(temp_path_.c_str());
    throw ArtifactWriteError("cannot create " + temp_path_.string() + ": no file descriptor from HDF5");
  }
  impl_->link_plist = Handle(check(H5Pcreate(H5P_LINK_CREATE), "link plist"), H5Pclose);
  H5Pset_create_intermediate_group(impl_->link_plist.get(), 1);

  set_attribute("/", "software_name", kSoftwareName);
  set_attribute("/", "software_version", kSoftwareVersion);
  set_attribute("/", "git_commit", kGitCommit);
  set_attribute("/", "created", now_iso8601());
  set_attribute("/", "schema_name", provenance.schema_name);
  set_attribute("/", "schema_version", static_cast<std::int64_t>(provenance.schema_version), "1");
  set_attribute("/", "resolved_scene", provenance.resolved_scene_yaml);
  set_attribute("/", "config_hash", provenance.config_hash);
  std::string inputs;
  for (const auto& [name, hash] : provenance.input_hashes) inputs += (inputs.empty() ? "" : ",") + name + ":" + hash;
  set_attribute("/", "input_hashes", inputs);
  set_attribute("/", "artifact_hash", provenance.artifact_hash);
}

ArtifactWriter::~ArtifactWriter() {
  if (!committed_) {
    impl_->link_plist.reset();
    impl_->file.reset();
    if (!temp_path_.empty()) ::unlink(temp_path_.c_str());  // the name, never what it may point to
  }
}

namespace {
void write_dataset(hid_t file, hid_t lcpl, const std::string& name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& units,
                   const std::string& description) {
  Handle space(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "dataspace"),
               H5Sclose);
  Handle ds(check_write(H5Dcreate2(file, name.c_str(), file_type, space.get(), lcpl, H5P_DEFAULT, H5P_DEFAULT),
                        file, "cannot create dataset '" + name + "' (does it exist already?)"),
            H5Dclose);
  bool empty = false;
  for (hsize_t d : dims) empty = empty || d == 0;
  if (!empty)
    check_write(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file, "dataset '" + name + "'");
  write_string_attribute(ds.get(), "units", units);
  write_string_attribute(ds.get(), "description", description);
}

// A dataset without a description is a programming error, caught by any test that
// writes it (docs/artifacts.md: every dataset has units and a description).
void require_description(const std::string& name, const std::string& description) {
  if (description.empty()) throw std::logic_error("artifact dataset '" + name + "' written without a description");
}
}  // namespace

void ArtifactWriter::write(const std::string& name, const std::vector<double>& values,
                           const std::string& units, const std::string& description) {
  require_description(name, description);
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
                {values.size()}, values.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write(const std::string& name, const std::vector<std::int64_t>& values,
                           const std::string& units, const std::string& description) {
  require_description(name, description);
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_INT64, H5T_STD_I64LE,
                {values.size()}, values.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write_matrix(const std::string& name, const Matrix& m, const std::string& units,
                                  const std::string& description) {
  require_description(name, description);
  if (m.data.size() != m.rows * m.cols) throw ArtifactError("write_matrix '" + name + "': size mismatch");
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
                {m.rows, m.cols}, m.data.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write_int_matrix(const std::string& name, const std::vector<std::int64_t>& data,
                                      std::size_t rows, std::size_t cols, const std::string& units,
                                      const std::string& description) {
  require_description(name, description);
  if (data.size() != rows * cols) throw ArtifactError("write_int_matrix '" + name + "': size mismatch");
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_INT64, H5T_STD_I64LE,
                {rows, cols}, data.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write_strings(const std::string& name, const std::vector<std::string>& values,
                                   const std::string& description) {
  require_description(name, description);
  std::vector<const char*> ptrs;
  for (const auto& s : values) ptrs.push_back(s.c_str());
  Handle type = vl_string_type();
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, type.get(), type.get(), {values.size()},
                ptrs.data(), "1", description);
}

void ArtifactWriter::write_scalar(const std::string& name, double value, const std::string& units,
                                  const std::string& description) {
  require_description(name, description);
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle ds(check_write(H5Dcreate2(impl_->file.get(), name.c_str(), H5T_IEEE_F64LE, space.get(),
                                   impl_->link_plist.get(), H5P_DEFAULT, H5P_DEFAULT),
                        impl_->file.get(), "cannot create dataset '" + name + "'"),
            H5Dclose);
  check_write(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value), impl_->file.get(),
              "dataset '" + name + "'");
  write_string_attribute(ds.get(), "units", units.empty() ? "1" : units);
  write_string_attribute(ds.get(), "description", description);
}

namespace {
Handle object_for_attribute(hid_t file, hid_t lcpl, const std::string& object) {
  if (object.empty() || object == "/") return open_object(file, "/");
  if (!path_exists(file, object)) {
    // Attributes on a group that does not exist yet: create the group.
    Handle g(check(H5Gcreate2(file, object.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT),
                   "cannot create group " + object),
             H5Gclose);
  }
  return open_object(file, object);
}
}  // namespace

void ArtifactWriter::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle obj = object_for_attribute(impl_->file.get(), impl_->link_plist.get(), object);
  write_string_attribute(obj.get(), name, value);
}

void ArtifactWriter::set_attribute(const std::string& object, const std::string& name, double value,
                                   const std::string& units) {
  Handle obj = object_for_attribute(impl_->file.get(), impl_->link_plist.get(), object);
  write_numeric_attribute(obj.get(), name, H5T_NATIVE_DOUBLE, value);
  write_string_attribute(obj.get(), name + kAttributeUnitsSuffix, units.empty() ? "1" : units);
}

void ArtifactWriter::set_attribute(const std::string& object, const std::string& name, std::int64_t value,
                                   const std::string& units) {
  Handle obj = object_for_attribute(impl_->file.get(), impl_->link_plist.get(), object);
  write_numeric_attribute(obj.get(), name, H5T_NATIVE_INT64, value);
  write_string_attribute(obj.get(), name + kAttributeUnitsSuffix, units.empty() ? "1" : units);
}

void ArtifactWriter::commit() {
  if (committed_) return;
  // Cached chunks and metadata reach the disk here: a full disk fails here, before
  // anything is renamed, and the destructor removes the temporary file.
  check_write(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), impl_->file.get(), "flush");
  impl_->link_plist.reset();
  std::string closing_name = file_name_of(impl_->file.get());
  herr_t closed = H5Fclose(impl_->file.release());  // closed (or unusable) either way
  if (closed < 0)
    throw ArtifactWriteError("cannot write " + closing_name + ": close: " + hdf5_error_detail() +
                             " (disk full or out of quota?)");
  seal_with_checksum(impl_->fd, temp_path_);
  if (::close(impl_->fd) != 0) {
    impl_->fd = -1;
    throw ArtifactWriteError("cannot write " + temp_path_.string() + ": close: " + std::strerror(errno));
  }
  impl_->fd = -1;
  std::error_code ec;
  std::filesystem::rename(temp_path_, final_path_, ec);  // atomic on one filesystem
  if (ec)
    throw ArtifactWriteError("cannot rename " + temp_path_.string() + " to " + final_path_.string() + ": " +
                             ec.message());
  committed_ = true;
}

// ---------------------------------------------------------------------------

struct ArtifactReader::Impl {
  Handle file;
  std::uintmax_t file_size = 0;  // bytes; bounds what a dataset may claim to hold
  std::string content_id;        // from the checksum over the file's bytes
};

namespace {
// Data that lives in another file is refused (docs/limits.md): the cache identifies an
// input by this file's bytes (content_id), so an external link, a virtual dataset or
// a dataset with external raw storage would let a change to the other file pass as
// "inputs unchanged". Soft links stay inside the file and are allowed.
constexpr std::size_t kMaxLinksVisited = 100000;  // tidalfrag's artifacts hold < 1,000

struct OutsideDataSearch {
  std::size_t links = 0;
  std::string found;  // "<object>: <why>" for the first object whose data is outside
  bool too_many = false;
};

herr_t find_data_outside(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto& search = *static_cast<OutsideDataSearch*>(data);
  if (++search.links > kMaxLinksVisited) {
    search.too_many = true;
    return 1;
  }
  const std::string object = std::string("/") + name;
  if (info->type == H5L_TYPE_EXTERNAL || info->type >= H5L_TYPE_UD_MIN) {
    search.found = object + "' is " + (info->type == H5L_TYPE_EXTERNAL ? "an external link" : "a user-defined link") +
                   " into another file";
    return 1;
  }
  if (info->type != H5L_TYPE_HARD) return 0;
  H5O_info_t object_info;
  if (H5Oget_info_by_name2(group, name, &object_info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 ||
      object_info.type != H5O_TYPE_DATASET)
    return 0;
  hid_t ds = H5Dopen2(group, name, H5P_DEFAULT);
  if (ds < 0) return 0;  // a damaged dataset is reported when it is read
  Handle dataset(ds, H5Dclose);
  Handle dcpl(H5Dget_create_plist(ds), H5Pclose);
  if (dcpl.get() < 0) return 0;
  if (H5Pget_layout(dcpl.get()) == H5D_VIRTUAL) {
    search.found = object + "' is a virtual dataset (its data is mapped from other files)";
    return 1;
  }
  if (H5Pget_external_count(dcpl.get()) > 0) {
    search.found = object + "' keeps its data in external raw files";
    return 1;
  }
  return 0;
}

void refuse_data_outside_file(hid_t file, const std::filesystem::path& path) {
  OutsideDataSearch search;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, find_data_outside, &search);
  if (search.too_many)
    throw ArtifactError(path.string() + " holds more than " + std::to_string(kMaxLinksVisited) +
                        " objects; not an artifact tidalfrag wrote");
  if (!search.found.empty())
    throw ArtifactError(path.string() + ": '" + search.found +
                        "; tidalfrag reads only data stored in the file itself (the cache could not see a "
                        "change to the other file). Copy the data in, e.g. h5copy or h5py's f.copy");
}
}  // namespace

ArtifactReader::ArtifactReader(const std::filesystem::path& path, const std::string& expected_schema,
                               int expected_version)
    : impl_(std::make_unique<Impl>()), path_(path) {
  silence_hdf5_errors();
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) throw ArtifactError("artifact " + path_.string() + " does not exist");
  if (std::filesystem::is_directory(path_, ec))
    throw ArtifactError(path_.string() + " is a directory, not an artifact (.h5 file)");
  impl_->file_size = std::filesystem::file_size(path_, ec);
  if (ec) throw ArtifactError(path_.string() + ": cannot read the file: " + ec.message());
  if (impl_->file_size == 0) throw ArtifactError(path_.string() + " is empty (0 bytes), not an artifact");
  impl_->content_id = verify_checksum(path_, impl_->file_size);  // before libhdf5 reads a byte of it
  if (H5Fis_hdf5(path_.c_str()) <= 0)
    throw ArtifactError(path_.string() + " is not an HDF5 file (no HDF5 signature after its checksum block)");
  hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw ArtifactError(path_.string() + " is a damaged HDF5 file: " + hdf5_error_detail() +
                        " (truncated or corrupted; rerun the stage that writes it)");
  impl_->file = Handle(f, H5Fclose);
  refuse_data_outside_file(f, path_);
  if (!expected_schema.empty()) {
    std::string found = has_attribute("/", "schema_name") ? attribute("/", "schema_name") : "(none)";
    const int version = schema_version();
    if (found != expected_schema || (expected_version > 0 && version != expected_version))
      throw ArtifactError(path_.string() + ": expected schema '" + expected_schema + "' version " +
                          std::to_string(expected_version) + ", found '" + found + "' version " +
                          std::to_string(version) + " (rerun the stage that writes it)");
  }
}

ArtifactReader::~ArtifactReader() = default;

int ArtifactReader::schema_version() const {
  if (!has_attribute("/", "schema_version")) return -1;
  const double v = attribute_double("/", "schema_version");
  if (!(v >= 0.0 && v <= 1e6 && v == std::floor(v)))
    throw ArtifactError(path_.string() + ": attribute 'schema_version' is " + std::to_string(v) +
                        "; expected a whole number (the file is damaged or was not written by tidalfrag)");
  return static_cast<int>(v);
}

const std::string& ArtifactReader::content_id() const { return impl_->content_id; }

bool ArtifactReader::has(const std::string& name) const { return path_exists(impl_->file.get(), name); }

std::vector<std::string> ArtifactReader::list(const std::string& group) const {
  std::vector<std::string> names;
  Handle g(check_read(H5Gopen2(impl_->file.get(), group.c_str(), H5P_DEFAULT), path_, "group '" + group + "'"),
           H5Gclose);
  H5G_info_t info;
  check_read(H5Gget_info(g.get(), &info), path_, "the links of group '" + group + "'");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    check_read(len < 0 ? -1 : 0, path_, "link " + std::to_string(i) + " of group '" + group + "'");
    std::string name(static_cast<std::size_t>(len), '\0');
    check_read(H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                                  static_cast<std::size_t>(len) + 1, H5P_DEFAULT) < 0 ? -1 : 0,
               path_, "link " + std::to_string(i) + " of group '" + group + "'");
    names.push_back(name);
  }
  return names;
}

namespace {
Handle open_dataset(hid_t file, const std::filesystem::path& path, const std::string& name) {
  if (!path_exists(file, name))
    throw ArtifactError(path.string() + ": dataset '" + name + "' is missing");
  return Handle(check_read(H5Dopen2(file, name.c_str(), H5P_DEFAULT), path, "dataset '" + name + "'"), H5Dclose);
}

std::vector<hsize_t> dataset_dims(hid_t ds, const std::filesystem::path& path, const std::string& name) {
  Handle space(check_read(H5Dget_space(ds), path, "the shape of dataset '" + name + "'"), H5Sclose);
  int rank = check_read(H5Sget_simple_extent_ndims(space.get()), path, "the rank of dataset '" + name + "'");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) check_read(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), path, "the shape of '" + name + "'");
  return dims;
}

// Elements of a dataset about to be read into memory of `element_size` bytes each. A
// damaged header can claim any shape: the product must not overflow, and the data must
// fit the file (allowing for compression by foreign writers), so a corrupted file is an
// error rather than an enormous allocation.
std::size_t checked_element_count(hid_t ds, const std::vector<hsize_t>& dims, std::size_t element_size,
                                  std::uintmax_t file_size, const std::filesystem::path& path,
                                  const std::string& name) {
  std::size_t n = 1;
  for (hsize_t d : dims) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d)
      throw ArtifactError(path.string() + ": dataset '" + name + "' claims an impossible shape (the file is corrupted)");
    n *= static_cast<std::size_t>(d);
  }
  if (n == 0) return 0;
  const double bytes = static_cast<double>(n) * static_cast<double>(element_size);
  const double stored = static_cast<double>(std::min<std::uintmax_t>(H5Dget_storage_size(ds), file_size));
  const double allowed = std::max(1024.0 * stored, double(1 << 20));
  if (bytes > allowed)
    throw ArtifactError(path.string() + ": dataset '" + name + "' claims " + std::to_string(n) +
                        " elements, but the file holds only " + std::to_string(static_cast<long long>(stored)) +
                        " bytes of it (the file is corrupted or truncated; rerun the stage that writes it)");
  return n;
}
// A dataset read as numbers must hold numbers: IEEE floats of 32 or 64 bits, or plain
// integers (converted exactly below 2^53). A float16, a boolean (h5py writes an enum),
// a string or a compound would be converted by HDF5 into values no writer meant, or
// not at all.
void check_numeric_type(hid_t ds, const std::filesystem::path& path, const std::string& name) {
  Handle type(check_read(H5Dget_type(ds), path, "the type of dataset '" + name + "'"), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  if (c == H5T_INTEGER && size <= 8) return;
  if (c == H5T_FLOAT && (size == 4 || size == 8)) return;
  const std::string found = c == H5T_FLOAT     ? std::to_string(8 * size) + "-bit float"
                            : c == H5T_ENUM    ? "an enum (a boolean?)"
                            : c == H5T_STRING  ? "strings"
                            : c == H5T_INTEGER ? std::to_string(8 * size) + "-bit integer"
                                               : "a non-numeric type";
  throw ArtifactError(path.string() + ": dataset '" + name + "' holds " + found +
                      "; expected 32- or 64-bit floats (the file was not written by tidalfrag)");
}
}  // namespace

std::vector<double> ArtifactReader::read_doubles(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  check_numeric_type(ds.get(), path_, name);
  std::vector<double> out(checked_element_count(ds.get(), dataset_dims(ds.get(), path_, name), sizeof(double),
                                                impl_->file_size, path_, name));
  if (!out.empty())
    check_read(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path_,
               "dataset '" + name + "' as numbers");
  return out;
}

std::vector<std::int64_t> ArtifactReader::read_ints(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  check_numeric_type(ds.get(), path_, name);
  std::vector<std::int64_t> out(checked_element_count(ds.get(), dataset_dims(ds.get(), path_, name),
                                                      sizeof(std::int64_t), impl_->file_size, path_, name));
  if (!out.empty())
    check_read(H5Dread(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path_,
               "dataset '" + name + "' as integers");
  return out;
}

Matrix ArtifactReader::read_matrix(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  check_numeric_type(ds.get(), path_, name);
  auto dims = dataset_dims(ds.get(), path_, name);
  if (dims.size() != 2)
    throw ArtifactError(path_.string() + ": dataset '" + name + "' has rank " + std::to_string(dims.size()) +
                        ", expected a 2-D table");
  Matrix m;
  m.data.resize(checked_element_count(ds.get(), dims, sizeof(double), impl_->file_size, path_, name));
  m.rows = dims[0];
  m.cols = dims[1];
  if (!m.data.empty())
    check_read(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data.data()), path_,
               "dataset '" + name + "' as numbers");
  return m;
}

std::vector<std::string> ArtifactReader::read_strings(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  std::size_t n = checked_element_count(ds.get(), dataset_dims(ds.get(), path_, name), sizeof(char*),
                                        impl_->file_size, path_, name);
  std::vector<std::string> out;
  if (n == 0) return out;
  Handle type = vl_string_type();
  std::vector<char*> ptrs(n, nullptr);
  check_read(H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), path_,
             "dataset '" + name + "' as strings");
  for (char* p : ptrs) out.emplace_back(p ? p : "");
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, ptrs.data());
  return out;
}

double ArtifactReader::read_scalar(const std::string& name) const {
  auto v = read_doubles(name);
  if (v.size() != 1) throw ArtifactError(path_.string() + ": '" + name + "' is not a scalar");
  return v[0];
}

std::vector<std::size_t> ArtifactReader::shape(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  auto dims = dataset_dims(ds.get(), path_, name);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

bool ArtifactReader::has_attribute(const std::string& object, const std::string& name) const {
  std::string o = object.empty() ? "/" : object;
  if (!path_exists(impl_->file.get(), o)) return false;
  return H5Aexists_by_name(impl_->file.get(), o.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

namespace {
// An object with more attributes than this is not one a tidalfrag stage wrote.
herr_t names_limit(std::size_t count) { return count > 10000 ? 1 : 0; }
}  // namespace

std::vector<std::string> ArtifactReader::attribute_names(const std::string& object) const {
  const std::string o = object.empty() ? "/" : object;
  std::vector<std::string> names;
  if (!path_exists(impl_->file.get(), o)) return names;
  Handle obj = open_object(impl_->file.get(), o);
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return names_limit(static_cast<std::vector<std::string>*>(data)->size());
  };
  hsize_t index = 0;
  check_read(H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), path_,
             "the attributes of '" + o + "'");
  return names;
}

bool ArtifactReader::attribute_is_numeric(const std::string& object, const std::string& name) const {
  const std::string o = object.empty() ? "/" : object;
  if (!has_attribute(o, name)) return false;
  Handle attr(check_read(H5Aopen_by_name(impl_->file.get(), o.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                         path_, "attribute '" + name + "' of '" + o + "'"),
              H5Aclose);
  Handle type(check_read(H5Aget_type(attr.get()), path_, "the type of attribute '" + name + "'"), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  return c == H5T_INTEGER || c == H5T_FLOAT;
}

namespace {
// Attributes are read into one value; a damaged (or foreign) file may hold an array.
void require_single_value(hid_t attr, const std::filesystem::path& path, const std::string& what) {
  Handle space(check_read(H5Aget_space(attr), path, "the shape of " + what), H5Sclose);
  hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n != 1)
    throw ArtifactError(path.string() + ": " + what + " holds " + std::to_string(static_cast<long long>(n)) +
                        " values, expected one");
}

// Opens a present, single-valued attribute of `file`; `what` names it for messages.
Handle open_single_attribute(const ArtifactReader& reader, hid_t file, const std::filesystem::path& path,
                             const std::string& object, const std::string& name, std::string& what) {
  const std::string o = object.empty() ? "/" : object;
  if (!reader.has_attribute(o, name))
    throw ArtifactError(path.string() + ": attribute '" + name + "' of '" + o + "' is missing");
  what = "attribute '" + name + "' of '" + o + "'";
  Handle attr(check_read(H5Aopen_by_name(file, o.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), path, what),
              H5Aclose);
  require_single_value(attr.get(), path, what);
  return attr;
}
}  // namespace


std::string ArtifactReader::attribute(const std::string& object, const std::string& name) const {
  std::string what;
  Handle attr = open_single_attribute(*this, impl_->file.get(), path_, object, name, what);
  Handle ftype(check_read(H5Aget_type(attr.get()), path_, "the type of " + what), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING) {
    std::ostringstream out;
    out.precision(17);
    out << attribute_double(object, name);
    return out.str();
  }
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle type = vl_string_type();
    char* p = nullptr;
    check_read(H5Aread(attr.get(), type.get(), &p), path_, what);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  std::size_t size = H5Tget_size(ftype.get());
  if (size == 0 || size > H5Aget_storage_size(attr.get()))
    throw ArtifactError(path_.string() + ": " + what + " claims a string longer than it stores (the file is corrupted)");
  std::string s(size, '\0');
  check_read(H5Aread(attr.get(), ftype.get(), s.data()), path_, what);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::string ArtifactReader::attribute_units(const std::string& object, const std::string& name) const {
  const std::string companion = name + kAttributeUnitsSuffix;
  return has_attribute(object, companion) ? attribute(object, companion) : std::string();
}

double ArtifactReader::attribute_double(const std::string& object, const std::string& name) const {
  std::string what;
  Handle attr = open_single_attribute(*this, impl_->file.get(), path_, object, name, what);
  Handle ftype(check_read(H5Aget_type(attr.get()), path_, "the type of " + what), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(ftype.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    throw ArtifactError(path_.string() + ": " + what + " is not a number");
  double v = 0.0;
  check_read(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), path_, what + " as a number");
  return v;
}

std::string ArtifactReader::units(const std::string& name) const { return attribute(name, "units"); }

}  // namespace tidalfrag
