#pragma once
// The flyby's snapshots (docs/artifacts.md, dem_snapshots/snapshot_NNNN.h5, schema
// tidalfrag.dem_snapshot) at flyby.snapshots.times, and the XDMF sidecar
// dem_snapshots.xdmf that lists them with dem.h5's final state as a time series
// ParaView opens.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

class SnapshotSeries {
 public:
  // `times` (sorted, s since periastron) at or before `now` are past: not taken again,
  // and after a resume the files they left are listed again at the times they hold.
  SnapshotSeries(std::filesystem::path output_dir, std::vector<double> times, std::size_t count, double now,
                 bool resumed);
  // True when a snapshot is due at time t (the caller then fetches the particles, which
  // costs a copy into caller order: not something to do every step).
  bool due(double t) const { return next_ < times_.size() && t >= times_[next_]; }
  // Writes every snapshot due at time t (touching groups at `link_fraction`) and the sidecar.
  void take_due(double t, const ParticleArrays& p, double link_fraction);
  // Lists the final state (dem.h5, committed after this) last, when the run has snapshots.
  void finish(double t_end);

  struct Entry {
    double time;       // s since periastron, as taken
    std::string file;  // relative to the output directory
  };

 private:
  std::filesystem::path output_dir_;
  std::vector<double> times_;
  std::size_t count_;
  std::size_t next_ = 0;
  std::vector<Entry> entries_;
  void write_sidecar() const;
};

}  // namespace tidalfrag::dem
