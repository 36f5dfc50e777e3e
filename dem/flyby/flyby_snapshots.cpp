#include "dem/flyby/flyby_snapshots.hpp"

#include <sstream>
#include <utility>

#include "core/artifact.hpp"
#include "core/number_format.hpp"
#include "core/safe_file.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/flyby/fragments.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

namespace fs = std::filesystem;

namespace {

void write_snapshot(const fs::path& path, const ParticleArrays& p,
                    const std::vector<std::int64_t>& labels, double t) {
  create_directories_no_symlinks(path.parent_path().parent_path(), path.parent_path().filename());
  Provenance prov;
  prov.schema_name = dem_artifact::snapshot_schema().name;
  ArtifactWriter w(path, prov);
  write_particles(w, p);
  write(w, dem_artifact::snapshot_group, labels);
  write_attribute(w, dem_artifact::attr::state_time, t);
  w.commit();
}

// Temporal collection of point clouds that ParaView's XDMF reader opens.
void write_xdmf(const fs::path& path, const std::vector<SnapshotSeries::Entry>& entries, std::size_t count) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
       "<Xdmf Version=\"3.0\">\n <Domain>\n"
       "  <Grid Name=\"flyby\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries) {
    const std::string n = std::to_string(count);
    auto item = [&](const std::string& dims, const std::string& type, const std::string& dataset) {
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type +
             "\" Precision=\"8\" Format=\"HDF\">" + e.file + ":" + dataset + "</DataItem>";
    };
    x << "   <Grid Name=\"t=" << readable_number(e.time, 8) << " s\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << readable_number(e.time, 12) << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">" << item(n + " 3", "Float", "/particles/position")
      << "</Geometry>\n"
      << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">"
      << item(n, "Float", "/particles/radius") << "</Attribute>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
      << item(n + " 3", "Float", "/particles/velocity") << "</Attribute>\n"
      << "    <Attribute Name=\"fragment\" AttributeType=\"Scalar\" Center=\"Node\">"
      << item(n, "Int", "/particles/fragment") << "</Attribute>\n"
      << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  replace_file_atomically(path, x.str());  // unpredictable exclusive temporary, never through a link
}

// The time a snapshot was taken (its `time` attribute: the step that reached the
// nominal time), for the XDMF after a resume; `nominal` if it cannot be read.
double snapshot_time(const fs::path& path, double nominal) {
  try {
    ArtifactReader r(path, dem_artifact::snapshot_schema().name, dem_artifact::snapshot_schema().version);
    return r.attribute_double("/", dem_artifact::attr::state_time.name);
  } catch (const std::exception&) {
    return nominal;
  }
}

std::string snapshot_name(std::size_t index) {
  std::ostringstream s;
  s << "dem_snapshots/snapshot_";
  s.width(4);
  s.fill('0');
  s << index << ".h5";
  return s.str();
}

}  // namespace

SnapshotSeries::SnapshotSeries(fs::path output_dir, std::vector<double> times, std::size_t count, double now,
                               bool resumed)
    : output_dir_(std::move(output_dir)), times_(std::move(times)), count_(count) {
  for (; next_ < times_.size(); ++next_) {
    if (times_[next_] > now) break;
    const std::string file = snapshot_name(next_);
    if (resumed && fs::exists(output_dir_ / file))
      entries_.push_back({snapshot_time(output_dir_ / file, times_[next_]), file});
  }
}

void SnapshotSeries::take_due(double t, const ParticleArrays& p, double link_fraction) {
  while (due(t)) {
    const std::string file = snapshot_name(next_);
    write_snapshot(output_dir_ / file, p, touching_groups(p, link_fraction), t);
    entries_.push_back({t, file});
    write_sidecar();
    ++next_;
  }
}

void SnapshotSeries::finish(double t_end) {
  if (entries_.empty() && times_.empty()) return;
  entries_.push_back({t_end, "dem.h5"});
  write_sidecar();
}

void SnapshotSeries::write_sidecar() const { write_xdmf(output_dir_ / "dem_snapshots.xdmf", entries_, count_); }

}  // namespace tidalfrag::dem
