#include "core/artifact.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <mutex>
#include <sstream>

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

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

void silence_hdf5_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw ArtifactError("HDF5: " + what);
  return id;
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
};

ArtifactWriter::ArtifactWriter(const std::filesystem::path& final_path, const Provenance& provenance)
    : impl_(std::make_unique<Impl>()), final_path_(final_path) {
  silence_hdf5_errors();
  if (final_path_.has_parent_path()) std::filesystem::create_directories(final_path_.parent_path());
  temp_path_ = final_path_;
  temp_path_ += ".tmp-" + std::to_string(::getpid());
  hid_t f = H5Fcreate(temp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw ArtifactError("cannot create " + temp_path_.string() + " (is the directory writable?)");
  impl_->file = Handle(f, H5Fclose);
  impl_->link_plist = Handle(check(H5Pcreate(H5P_LINK_CREATE), "link plist"), H5Pclose);
  H5Pset_create_intermediate_group(impl_->link_plist.get(), 1);

  set_attribute("/", "software_name", kSoftwareName);
  set_attribute("/", "software_version", kSoftwareVersion);
  set_attribute("/", "git_commit", kGitCommit);
  set_attribute("/", "created", now_iso8601());
  set_attribute("/", "schema_name", provenance.schema_name);
  set_attribute("/", "schema_version", static_cast<std::int64_t>(provenance.schema_version));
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
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

namespace {
void write_dataset(hid_t file, hid_t lcpl, const std::string& name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& units,
                   const std::string& description) {
  Handle space(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "dataspace"),
               H5Sclose);
  Handle ds(check(H5Dcreate2(file, name.c_str(), file_type, space.get(), lcpl, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create dataset '" + name + "' (does it exist already?)"),
            H5Dclose);
  bool empty = false;
  for (hsize_t d : dims) empty = empty || d == 0;
  if (!empty) check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write '" + name + "'");
  if (!units.empty()) write_string_attribute(ds.get(), "units", units);
  if (!description.empty()) write_string_attribute(ds.get(), "description", description);
}
}  // namespace

void ArtifactWriter::write(const std::string& name, const std::vector<double>& values,
                           const std::string& units, const std::string& description) {
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
                {values.size()}, values.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write(const std::string& name, const std::vector<std::int64_t>& values,
                           const std::string& units, const std::string& description) {
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_INT64, H5T_STD_I64LE,
                {values.size()}, values.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write_matrix(const std::string& name, const Matrix& m, const std::string& units,
                                  const std::string& description) {
  if (m.data.size() != m.rows * m.cols) throw ArtifactError("write_matrix '" + name + "': size mismatch");
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
                {m.rows, m.cols}, m.data.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write_int_matrix(const std::string& name, const std::vector<std::int64_t>& data,
                                      std::size_t rows, std::size_t cols, const std::string& units,
                                      const std::string& description) {
  if (data.size() != rows * cols) throw ArtifactError("write_int_matrix '" + name + "': size mismatch");
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, H5T_NATIVE_INT64, H5T_STD_I64LE,
                {rows, cols}, data.data(), units.empty() ? "1" : units, description);
}

void ArtifactWriter::write_strings(const std::string& name, const std::vector<std::string>& values,
                                   const std::string& description) {
  std::vector<const char*> ptrs;
  for (const auto& s : values) ptrs.push_back(s.c_str());
  Handle type = vl_string_type();
  write_dataset(impl_->file.get(), impl_->link_plist.get(), name, type.get(), type.get(), {values.size()},
                ptrs.data(), "1", description);
}

void ArtifactWriter::write_scalar(const std::string& name, double value, const std::string& units,
                                  const std::string& description) {
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle ds(check(H5Dcreate2(impl_->file.get(), name.c_str(), H5T_IEEE_F64LE, space.get(),
                             impl_->link_plist.get(), H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create dataset '" + name + "'"),
            H5Dclose);
  check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value), "write " + name);
  write_string_attribute(ds.get(), "units", units.empty() ? "1" : units);
  if (!description.empty()) write_string_attribute(ds.get(), "description", description);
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

void ArtifactWriter::set_attribute(const std::string& object, const std::string& name, double value) {
  Handle obj = object_for_attribute(impl_->file.get(), impl_->link_plist.get(), object);
  write_numeric_attribute(obj.get(), name, H5T_NATIVE_DOUBLE, value);
}

void ArtifactWriter::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  Handle obj = object_for_attribute(impl_->file.get(), impl_->link_plist.get(), object);
  write_numeric_attribute(obj.get(), name, H5T_NATIVE_INT64, value);
}

void ArtifactWriter::commit() {
  if (committed_) return;
  check(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), "flush " + temp_path_.string());
  impl_->link_plist.reset();
  impl_->file.reset();
  std::filesystem::rename(temp_path_, final_path_);  // atomic on one filesystem
  committed_ = true;
}

// ---------------------------------------------------------------------------

struct ArtifactReader::Impl {
  Handle file;
};

ArtifactReader::ArtifactReader(const std::filesystem::path& path, const std::string& expected_schema,
                               int expected_version)
    : impl_(std::make_unique<Impl>()), path_(path) {
  silence_hdf5_errors();
  if (!std::filesystem::exists(path_)) throw ArtifactError("artifact " + path_.string() + " does not exist");
  hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw ArtifactError(path_.string() + " is not a readable HDF5 file");
  impl_->file = Handle(f, H5Fclose);
  if (!expected_schema.empty()) {
    std::string found = has_attribute("/", "schema_name") ? attribute("/", "schema_name") : "(none)";
    int version = has_attribute("/", "schema_version")
                      ? static_cast<int>(attribute_double("/", "schema_version"))
                      : -1;
    if (found != expected_schema || (expected_version > 0 && version != expected_version))
      throw ArtifactError(path_.string() + ": expected schema '" + expected_schema + "' version " +
                          std::to_string(expected_version) + ", found '" + found + "' version " +
                          std::to_string(version) + " (rerun the stage that writes it)");
  }
}

ArtifactReader::~ArtifactReader() = default;

bool ArtifactReader::has(const std::string& name) const { return path_exists(impl_->file.get(), name); }

std::vector<std::string> ArtifactReader::list(const std::string& group) const {
  std::vector<std::string> names;
  Handle g(check(H5Gopen2(impl_->file.get(), group.c_str(), H5P_DEFAULT), "no group " + group), H5Gclose);
  H5G_info_t info;
  H5Gget_info(g.get(), &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), len + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

namespace {
Handle open_dataset(hid_t file, const std::filesystem::path& path, const std::string& name) {
  if (!path_exists(file, name))
    throw ArtifactError(path.string() + ": dataset '" + name + "' is missing");
  return Handle(check(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
}

std::vector<hsize_t> dataset_dims(hid_t ds) {
  Handle space(H5Dget_space(ds), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::size_t element_count(const std::vector<hsize_t>& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}
}  // namespace

std::vector<double> ArtifactReader::read_doubles(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  std::vector<double> out(element_count(dataset_dims(ds.get())));
  if (!out.empty())
    check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + name);
  return out;
}

std::vector<std::int64_t> ArtifactReader::read_ints(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  std::vector<std::int64_t> out(element_count(dataset_dims(ds.get())));
  if (!out.empty())
    check(H5Dread(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + name);
  return out;
}

Matrix ArtifactReader::read_matrix(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  auto dims = dataset_dims(ds.get());
  if (dims.size() != 2)
    throw ArtifactError(path_.string() + ": dataset '" + name + "' has rank " + std::to_string(dims.size()) +
                        ", expected a 2-D table");
  Matrix m;
  m.rows = dims[0];
  m.cols = dims[1];
  m.data.resize(m.rows * m.cols);
  if (!m.data.empty())
    check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data.data()), "read " + name);
  return m;
}

std::vector<std::string> ArtifactReader::read_strings(const std::string& name) const {
  Handle ds = open_dataset(impl_->file.get(), path_, name);
  std::size_t n = element_count(dataset_dims(ds.get()));
  std::vector<std::string> out;
  if (n == 0) return out;
  Handle type = vl_string_type();
  std::vector<char*> ptrs(n, nullptr);
  check(H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "read " + name);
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
  auto dims = dataset_dims(ds.get());
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

bool ArtifactReader::has_attribute(const std::string& object, const std::string& name) const {
  std::string o = object.empty() ? "/" : object;
  if (!path_exists(impl_->file.get(), o)) return false;
  return H5Aexists_by_name(impl_->file.get(), o.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string ArtifactReader::attribute(const std::string& object, const std::string& name) const {
  std::string o = object.empty() ? "/" : object;
  if (!has_attribute(o, name))
    throw ArtifactError(path_.string() + ": attribute '" + name + "' of '" + o + "' is missing");
  Handle attr(check(H5Aopen_by_name(impl_->file.get(), o.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                    "open attribute " + name),
              H5Aclose);
  Handle ftype(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING) {
    std::ostringstream out;
    out.precision(17);
    out << attribute_double(o, name);
    return out.str();
  }
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle type = vl_string_type();
    char* p = nullptr;
    check(H5Aread(attr.get(), type.get(), &p), "read attribute " + name);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  std::size_t size = H5Tget_size(ftype.get());
  std::string s(size, '\0');
  check(H5Aread(attr.get(), ftype.get(), s.data()), "read attribute " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

double ArtifactReader::attribute_double(const std::string& object, const std::string& name) const {
  std::string o = object.empty() ? "/" : object;
  if (!has_attribute(o, name))
    throw ArtifactError(path_.string() + ": attribute '" + name + "' of '" + o + "' is missing");
  Handle attr(check(H5Aopen_by_name(impl_->file.get(), o.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                    "open attribute " + name),
              H5Aclose);
  double v = 0.0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), "attribute '" + name + "' is not numeric");
  return v;
}

std::string ArtifactReader::units(const std::string& name) const { return attribute(name, "units"); }

}  // namespace tidalfrag
