// The cache checks content, not a label; keys that cannot change results stay out of
// it; bad artifact content and bad sweep points are input errors naming what the user
// wrote; temporaries are unpredictable and never written through links.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "core/artifact.hpp"
#include "core/safe_file.hpp"
#include "core/subprocess.hpp"
#include "core/scene.hpp"
#include "core/version.hpp"
#include "pipeline/content_checks.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/runner.hpp"
#include "pipeline/sweep.hpp"

using namespace tidalfrag;
using namespace tidalfrag::pipeline;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& tag) {
  fs::path dir = fs::temp_directory_path() / ("tidalfrag_security_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int runs_of_reader = 0;

// Reads "aggregate" and writes one number: stands in for the flyby.
class Reader : public Stage {
 public:
  const StageDescriptor& descriptor() const override {
    static const StageDescriptor d = [] {
      StageDescriptor s;
      s.name = "flyby";
      s.description = "stand-in";
      s.artifact = "dem";
      s.inputs = {"aggregate"};
      s.sections = {"flyby"};
      return s;
    }();
    return d;
  }
  void configure(ConfigNode& root, const SceneHeader&) override {
    value_ = root.child("flyby").quantity("value", dim::dimensionless, 1.0);
  }
  void run(const StageContext&, ArtifactWriter& out) override {
    ++runs_of_reader;
    if (value_ == 666) throw std::runtime_error("stand-in failure");
    out.write("value", std::vector<double>{value_}, "1", "test data");
  }

 private:
  double value_ = 0;
};

// The producer of "aggregate" (not run here: the scenes take the pile from inputs:).
class Producer : public Stage {
 public:
  const StageDescriptor& descriptor() const override {
    static const StageDescriptor d = [] {
      StageDescriptor s;
      s.name = "aggregate";
      s.description = "stand-in";
      s.artifact = "aggregate";
      s.sections = {"aggregate"};
      return s;
    }();
    return d;
  }
  void configure(ConfigNode&, const SceneHeader&) override {}
  void run(const StageContext&, ArtifactWriter&) override { throw std::logic_error("not run in these tests"); }
};

std::vector<std::unique_ptr<Stage>> reader_only() {
  std::vector<std::unique_ptr<Stage>> s;
  s.push_back(std::make_unique<Producer>());
  s.push_back(std::make_unique<Reader>());
  return s;
}

void write_consumer(const fs::path& scene, const fs::path& out, const fs::path& aggregate, double value = 2) {
  std::ofstream f(scene);
  f << "stages: [flyby]\noutput_dir: " << out.string() << "\ninputs: {aggregate: " << aggregate.string() << "}\n"
    << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 4.5e8 m}\nflyby: {value: " << value << "}\n";
}

std::string status_of(const fs::path& scene) {
  Plan plan = load_plan(scene.string(), "", reader_only());
  for (const auto& o : run_plan(plan, {}))
    if (o.stage == "flyby") return o.status;
  return "";
}

// An aggregate artifact with the given radius, mass and attributes, labelled `hash`.
void write_pile(const fs::path& path, const std::string& hash, double radius, double mass, double body_radius = 100,
                double bulk_density = 2000) {
  Provenance p;
  p.schema_name = "tidalfrag.aggregate";
  p.artifact_hash = hash;
  ArtifactWriter w(path, p);
  w.write_matrix("particles/position", stack_columns({0.0, 3.0}, {0.0, 0.0}, {0.0, 0.0}), "m", "test data");
  w.write_matrix("particles/velocity", stack_columns({0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}), "m/s", "test data");
  w.write_matrix("particles/spin", stack_columns({0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}), "rad/s", "test data");
  w.write("particles/radius", std::vector<double>{1.0, radius}, "m", "test data");
  w.write("particles/mass", std::vector<double>{10.0, mass}, "kg", "test data");
  w.set_attribute("/", "body_radius", body_radius, "1");
  w.set_attribute("/", "bulk_density", bulk_density, "1");
  w.commit();
}

// A plain HDF5 file (as h5py writes it: no checksum block) with a copied label.
void write_plain_hdf5(const fs::path& path, const std::string& hash, double value) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"software_name", "tidalfrag"}, {"schema_name", "tidalfrag.aggregate"}, {"artifact_hash", hash}}) {
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, text.size());
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, text.c_str());
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }
  hsize_t dims[1] = {1};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t d = H5Dcreate2(f, "value", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  H5Dclose(d);
  H5Sclose(space);
  H5Fclose(f);
}

}  // namespace

// The h5py attack: a new pile written over the old one with its attributes copied.
TEST(CacheContent, InputRewrittenWithItsLabelCopiedRerunsTheReader) {
  const fs::path dir = fresh("relabelled");
  const fs::path pile = dir / "shared" / "aggregate.h5";
  fs::create_directories(pile.parent_path());
  write_pile(pile, "label-A", 1.0, 10.0);
  write_consumer(dir / "scene.yaml", dir / "out", pile);
  runs_of_reader = 0;
  EXPECT_EQ(status_of(dir / "scene.yaml"), "ran");
  EXPECT_EQ(status_of(dir / "scene.yaml"), "reused");
  write_pile(pile, "label-A", 1.5, 33.75, 150);  // 1.5x larger, same label
  EXPECT_EQ(status_of(dir / "scene.yaml"), "ran");
  EXPECT_EQ(runs_of_reader, 2);
  // Its bytes are part of the stored provenance.
  ArtifactReader r(dir / "out" / "dem.h5");
  ArtifactReader in(pile);
  EXPECT_NE(r.attribute("/", "input_hashes").find(in.content_id()), std::string::npos);
}

TEST(CacheContent, PlainHdf5InputIsIdentifiedByAllItsBytes) {
  const fs::path dir = fresh("plain");
  const fs::path pile = dir / "aggregate.h5";
  write_plain_hdf5(pile, "copied-label", 1.0);
  write_consumer(dir / "scene.yaml", dir / "out", pile);
  EXPECT_EQ(status_of(dir / "scene.yaml"), "ran");
  EXPECT_EQ(status_of(dir / "scene.yaml"), "reused");
  const std::string before = ArtifactReader(pile).content_id();
  EXPECT_EQ(before.rfind("plain:", 0), 0u) << before;
  write_plain_hdf5(pile, "copied-label", 2.0);
  EXPECT_NE(ArtifactReader(pile).content_id(), before);
  EXPECT_EQ(status_of(dir / "scene.yaml"), "ran");
}

// Taken at build time: a clean tree gives the commit, uncommitted changes a marker.
TEST(CacheContent, CodeVersionCarriesTheCommitAndADirtyMarker) {
  const std::string src = TIDALFRAG_SOURCE_DIR;
  auto git = [&](std::vector<std::string> args) {  // no shell; "" when git fails
    args.insert(args.begin(), {"/usr/bin/git", "-C", src});
    const ProgramOutput p = capture_program(args);
    return p.result.exit_code == 0 ? p.output : std::string();
  };
  std::string head = git({"rev-parse", "--short=12", "HEAD"});
  if (head.empty()) GTEST_SKIP() << "not a git checkout";
  head.pop_back();
  const std::string version = kGitCommit;
  EXPECT_EQ(version.rfind(head, 0), 0u) << version << " does not start with HEAD " << head
                                        << " (rebuild: the version is taken at build time)";
  const bool dirty = !git({"status", "--porcelain"}).empty();
  EXPECT_EQ(version.find("-dirty-") != std::string::npos, dirty) << version;
}

TEST(CacheContent, ProgressAndCheckpointKeysStayOutOfTheHash) {
  const fs::path dir = fresh("neutral");
  auto hash_with = [&](const std::string& flyby_extra) {
    const fs::path scene = dir / "scene.yaml";
    std::ofstream(scene) << "stages: [aggregate, flyby]\noutput_dir: " << (dir / "out").string() << "\n"
                         << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m}\n"
                         << "aggregate: {count: 100}\nflyby:\n  end_time: 2 h\n" << flyby_extra;
    return load_plan(scene.string()).find("flyby")->config_hash;
  };
  const std::string base = hash_with("");
  EXPECT_EQ(hash_with("  progress_interval: 1 s\n"), base);
  EXPECT_EQ(hash_with("  checkpoint: {interval: 5 min, wall_interval: 60 s, enabled: false, resume: false}\n"), base);
  EXPECT_NE(hash_with("  exposure_interval: 7 min\n"), base);  // a key that does change results
}

TEST(CacheContent, FailedRunKeepsTheResolvedSceneOfThePreviousOne) {
  const fs::path dir = fresh("failed");
  const fs::path pile = dir / "aggregate.h5";
  write_pile(pile, "label", 1.0, 10.0);
  write_consumer(dir / "scene.yaml", dir / "out", pile, 2);
  EXPECT_EQ(status_of(dir / "scene.yaml"), "ran");
  const std::string before = slurp(dir / "out" / "scene.resolved.yaml");
  ASSERT_NE(before.find("value: 2"), std::string::npos) << before;
  write_consumer(dir / "scene.yaml", dir / "out", pile, 666);
  EXPECT_THROW(status_of(dir / "scene.yaml"), std::runtime_error);
  EXPECT_EQ(slurp(dir / "out" / "scene.resolved.yaml"), before);
  for (const auto& e : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp~tidalfrag-"), std::string::npos) << e.path();
}

namespace {
// A two-fragment dem.h5 written without the specs' checks, with one value changed.
void write_fragment_table(const fs::path& path, double spin_period, double axis_entry) {
  Provenance p;
  p.schema_name = "tidalfrag.dem";
  p.artifact_hash = "dem";
  ArtifactWriter w(path, p);
  const std::vector<double> two{1.0, 2.0};
  for (const char* name : {"fragments/mass", "fragments/a", "fragments/b", "fragments/c", "fragments/bulk_density",
                           "fragments/v_infinity", "fragments/periastron_distance", "fragments/eccentricity",
                           "fragments/exposure_time"})
    w.write(name, two, "1", "test data");
  w.write("fragments/escaping", std::vector<std::int64_t>{0, 0}, "1", "test data");
  w.write("fragments/count", std::vector<std::int64_t>{5, 5}, "1", "test data");
  w.write("fragments/effective_spin_period", std::vector<double>{3600.0, spin_period}, "s", "test data");
  Matrix axes{std::vector<double>(18, 0.0), 2, 9};
  for (int k = 0; k < 2; ++k) axes.data[9 * k] = axes.data[9 * k + 4] = axes.data[9 * k + 8] = 1.0;
  axes.data[9 + 4] = axis_entry;
  w.write_matrix("fragments/principal_axes", axes, "1", "test data");
  w.write_matrix("fragments/principal_moments", Matrix{{1, 2, 3, 1, 2, 3}, 2, 3}, "kg m^2", "test data");
  w.commit();
}
}  // namespace

// Issue 32 item 11: a NaN spin period or principal axis in a crafted dem.h5 is refused
// before drift or lightcurve reads it (they made NaN columns with exit 0); a body that
// does not turn keeps its infinite period.
TEST(ContentChecks, FragmentTableWithNaNSpinPeriodOrAxisIsRefused) {
  const fs::path dir = fresh("fragments");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  write_fragment_table(dir / "nan_period.h5", nan, 1.0);
  write_fragment_table(dir / "nan_axis.h5", 7200.0, nan);
  write_fragment_table(dir / "still.h5", inf, 1.0);
  for (const auto& [file, names] : {std::pair{"nan_period.h5", "dataset 'fragments/effective_spin_period' element 1 is nan"},
                                    std::pair{"nan_axis.h5", "dataset 'fragments/principal_axes' element 13 is nan"}}) {
    try {
      check_artifact_content(dir / file);
      ADD_FAILURE() << file << " accepted";
    } catch (const ArtifactError& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(check_artifact_content(dir / "still.h5"));
}

TEST(ContentChecks, NonPhysicalPileIsAnInputErrorNamingFileAndDataset) {
  const fs::path dir = fresh("content");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* file;
    double radius, mass, body_radius, bulk_density;
    const char* names;
  };
  for (const Case& c : {Case{"nan_radius.h5", nan, 1.0, 100, 2000, "dataset 'particles/radius' element 1 is nan"},
                        Case{"zero_radius.h5", 0.0, 1.0, 100, 2000, "dataset 'particles/radius' element 1 is 0"},
                        Case{"negative_mass.h5", 1.0, -5.0, 100, 2000, "dataset 'particles/mass' element 1 is -5"},
                        Case{"nan_body_radius.h5", 1.0, 1.0, nan, 2000, "attribute 'body_radius' is nan"},
                        Case{"negative_density.h5", 1.0, 1.0, 100, -3, "attribute 'bulk_density' is -3"}}) {
    const fs::path path = dir / c.file;
    write_pile(path, "x", c.radius, c.mass, c.body_radius, c.bulk_density);
    try {
      check_artifact_content(path);
      ADD_FAILURE() << c.file << " accepted";
    } catch (const ArtifactError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path.string()), std::string::npos) << m;
      EXPECT_NE(m.find(c.names), std::string::npos) << m;
    }
    EXPECT_THROW(verify_artifact(path), ArtifactError) << c.file;  // tidalfrag info
  }
  write_pile(dir / "good.h5", "x", 1.0, 1.0);
  EXPECT_NO_THROW(check_artifact_content(dir / "good.h5"));

  // Through a scene's inputs: refused before the stage runs, naming the file.
  write_consumer(dir / "scene.yaml", dir / "out", dir / "negative_mass.h5");
  runs_of_reader = 0;
  try {
    status_of(dir / "scene.yaml");
    ADD_FAILURE() << "a negative mass was accepted";
  } catch (const ArtifactError& e) {
    EXPECT_NE(std::string(e.what()).find("negative_mass.h5"), std::string::npos) << e.what();
  }
  EXPECT_EQ(runs_of_reader, 0);
  EXPECT_FALSE(fs::exists(dir / "out" / "dem.h5"));
}

TEST(SweepErrors, BadPointIsReportedAgainstTheGridKeyOrTheBaseScene) {
  const fs::path dir = fresh("sweep");
  std::ofstream(dir / "base.yaml") << "name: base\nstages: [aggregate]\nstar: {mass: 0.5 M_sun}\n"
                                   << "orbit: {periastron_distance: 3.5e8 m}\naggregate: {count: 100}\n";
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\noutput_dir: " << (dir / "out").string() << "\n"
                                    << "grid:\n  aggregate.count: [100, -5]\n";
  try {
    for (const auto& point : expand_sweep((dir / "sweep.yaml").string())) load_sweep_point(point);
    ADD_FAILURE() << "count -5 accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), (dir / "sweep.yaml").string());
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key_path(), "grid.aggregate.count");
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  // A fault of the base scene itself (not swept): the base file and its line.
  std::ofstream(dir / "base.yaml") << "name: base\nstages: [aggregate]\nstar: {mass: 0.5 M_sun}\n"
                                   << "orbit: {periastron_distance: 3.5e8 m}\naggregate: {count: 100, radius_ratio: 1000}\n";
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\noutput_dir: " << (dir / "out").string() << "\n"
                                    << "grid:\n  seed: [1, 2]\n";
  try {
    for (const auto& point : expand_sweep((dir / "sweep.yaml").string())) load_sweep_point(point);
    ADD_FAILURE() << "radius_ratio 1000 accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(fs::path(e.file()).filename(), "base.yaml") << e.what();
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_EQ(e.key_path(), "aggregate.radius_ratio");
  }
}

TEST(SceneName, MustBeOnePlainPathComponent) {
  for (const std::string& bad : std::vector<std::string>{"../../elsewhere", "a/b", ".", "..", "", "-rf", "a'b", "a;b", "x$(id)", "x`id`",
                                "a b", "\"q\"", std::string(201, 'a')}) {
    EXPECT_FALSE(is_safe_name(bad)) << bad;
  }
  for (const std::string& good : std::vector<std::string>{"quickstart", "fig1_dp3.5e8", "fig2b_C0.8__seed=2", "_x", "a+b"})
    EXPECT_TRUE(is_safe_name(good)) << good;
  EXPECT_EQ(safe_name_from("my scene'$(x)"), "my_scene___x_");
  EXPECT_EQ(safe_name_from(".hidden"), "_hidden");
  EXPECT_EQ(safe_name_from(""), "scene");
}

TEST(SafeFile, TemporaryNamesAreUnpredictableAndCreatedExclusively) {
  const fs::path dir = fresh("temporaries");
  std::set<std::string> names;
  for (int i = 0; i < 50; ++i) {
    TemporaryFile t = create_temporary(dir / "x.h5");
    EXPECT_GT(temporary_owner(t.path.filename().string()), 0) << t.path;
    EXPECT_TRUE(names.insert(t.path.string()).second) << "repeated " << t.path;
    ::close(t.fd);
  }
  // Two writers of one artifact in one process get different temporaries.
  Provenance p;
  p.schema_name = "tidalfrag.test";
  ArtifactWriter a(dir / "y.h5", p), b(dir / "y.h5", p);
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  EXPECT_NE(a.temporary_path().string().find(".tmp~tidalfrag-" + std::to_string(::getpid()) + "-"), std::string::npos);
}

TEST(SafeFile, ReplacingASymlinkReplacesTheLinkNotItsTarget) {
  const fs::path dir = fresh("replace");
  std::ofstream(dir / "victim") << "keep";
  fs::create_symlink(dir / "victim", dir / "report.md");
  replace_file_atomically(dir / "report.md", "new text\n");
  EXPECT_EQ(slurp(dir / "victim"), "keep");
  EXPECT_FALSE(fs::is_symlink(dir / "report.md"));
  EXPECT_EQ(slurp(dir / "report.md"), "new text\n");
}

TEST(SafeFile, TemporaryOwnerReadsOnlyTemporaryNames) {
  EXPECT_EQ(temporary_owner("drift.h5.tmp~tidalfrag-1234-0123456789abcdef"), 1234);
  EXPECT_EQ(temporary_owner("drift.h5.tmp~tidalfrag-1234-0123456789ab"), 0);  // 12 digits: not ours
  // Names a user may choose, the older forms included, are never a temporary's.
  EXPECT_EQ(temporary_owner("drift.h5.tmp-1234-0123456789ab"), 0);
  EXPECT_EQ(temporary_owner("scene.resolved.yaml.tmp-77"), 0);
  EXPECT_EQ(temporary_owner("thesis draft.docx.tmp-4194305"), 0);
  EXPECT_EQ(temporary_owner("results.tmp-20241221"), 0);
  EXPECT_EQ(temporary_owner("notes.tmp-draft"), 0);
  EXPECT_EQ(temporary_owner(".tmp~tidalfrag-12-0123456789abcdef"), 0);
  EXPECT_EQ(temporary_owner("drift.h5"), 0);
}

// Leftover cleanup removes only what this program recorded *and* named as a temporary:
// a user's file of any name, a planted record entry for it, or an unrecorded look-alike
// of a dead process survives (issue 32 item 5).
TEST(SafeFile, LeftoverCleanupRemovesOnlyRecordedTemporaries) {
  const fs::path dir = fresh("leftovers");
  fs::create_directories(dir / "plots");
  const pid_t child = ::fork();
  if (child == 0) {  // a run that dies with its temporaries in place
    TemporaryRecord record(dir);
    ::close(create_temporary(dir / "drift.h5").fd);
    ::close(create_temporary(dir / "plots" / "drift_speed.png").fd);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const std::string dead = std::to_string(child);
  const std::vector<std::string> users = {"thesis draft.docx.tmp-4194305", "results.tmp-20241221",
                                          "plots/fig.png.tmp-" + dead};
  const std::string unrecorded = "unrecorded.h5.tmp~tidalfrag-" + dead + "-0123456789abcdef";
  for (const auto& name : users) std::ofstream(dir / name) << "mine";
  std::ofstream(dir / unrecorded) << "mine";
  fs::create_directories(dir / ".." / "outside");
  std::ofstream(dir / ".." / "outside" / ("x.tmp~tidalfrag-" + dead + "-0123456789abcdef")) << "mine";
  {  // entries another user planted in the record: the user's files, a path outside
    std::ofstream planted(TemporaryRecord::record_path(dir), std::ios::app);
    for (const auto& name : users) planted << name << "\n";
    planted << "../outside/x.tmp~tidalfrag-" << dead << "-0123456789abcdef\n";
  }
  TemporaryRecord record(dir);
  EXPECT_EQ(record.remove_leftovers(), 2u);
  for (const auto& name : users) EXPECT_TRUE(fs::exists(dir / name)) << name << " was removed";
  EXPECT_TRUE(fs::exists(dir / unrecorded)) << "an unrecorded temporary-like name was removed";
  EXPECT_TRUE(fs::exists(dir / ".." / "outside" / ("x.tmp~tidalfrag-" + dead + "-0123456789abcdef")));
  for (const auto& e : fs::recursive_directory_iterator(dir)) {  // the killed run's two are gone
    const std::string name = e.path().filename().string();
    if (name != unrecorded) {
      EXPECT_EQ(name.find(".tmp~tidalfrag-"), std::string::npos) << e.path();
    }
  }
}

TEST(SafeFile, APlantedRecordIsRefusedNotTruncated) {
  const fs::path dir = fresh("record_links");
  std::ofstream(dir / "victim") << "precious";
  fs::create_hard_link(dir / "victim", TemporaryRecord::record_path(dir));
  EXPECT_THROW(TemporaryRecord record(dir), InputError);
  fs::remove(TemporaryRecord::record_path(dir));
  fs::create_symlink(dir / "victim", TemporaryRecord::record_path(dir));
  EXPECT_THROW(TemporaryRecord record(dir), InputError);
  std::ifstream in(dir / "victim");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious");
}

TEST(SafeFile, NoDirectoryIsCreatedThroughALink) {
  const fs::path dir = fresh("nolinks");
  fs::create_directories(dir / "elsewhere");
  fs::create_symlink(dir / "elsewhere", dir / "plots");
  EXPECT_THROW(create_directories_no_symlinks(dir, "plots/sub"), ArtifactWriteError);
  EXPECT_FALSE(fs::exists(dir / "elsewhere" / "sub"));
  create_directories_no_symlinks(dir, "a/b");
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
}

TEST(SafeFile, SweepScenesAreNotWrittenThroughLinks) {
  const fs::path dir = fresh("sweep_links");
  std::ofstream(dir / "base.yaml") << "name: base\nstages: [aggregate]\nstar: {mass: 0.5 M_sun}\n"
                                   << "orbit: {periastron_distance: 3.5e8 m}\naggregate: {count: 100}\n";
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\noutput_dir: " << (dir / "out").string() << "\n"
                                    << "grid:\n  seed: [1]\n";
  std::ofstream(dir / "victim") << "keep";
  fs::create_directories(dir / "out" / "scenes");
  fs::create_symlink(dir / "victim", dir / "out" / "scenes" / "base__seed=1.yaml");
  const auto points = expand_sweep((dir / "sweep.yaml").string());
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(slurp(dir / "victim"), "keep");
  EXPECT_FALSE(fs::is_symlink(points[0].scene_file));
  EXPECT_NO_THROW(load_sweep_point(points[0]));
}
