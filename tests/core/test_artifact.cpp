// HDF5 artifact layer: round trip, provenance, atomic commit, clear errors, external readers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/fragment_rule.hpp"
#include "core/schema.hpp"
#include "core/subprocess.hpp"
#include "dem/schema/dem_artifact.hpp"

using namespace tidalfrag;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("tidalfrag_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}
Provenance prov() {
  Provenance p;
  p.schema_name = "tidalfrag.test";
  p.schema_version = 2;
  p.resolved_scene_yaml = "name: t\n";
  p.config_hash = "abc";
  p.input_hashes = {{"dem", "123"}};
  p.artifact_hash = "fff";
  return p;
}
// /usr/bin/python3 -c CODE ARGS... (no shell: paths reach the script as sys.argv).
ProgramOutput python(const std::string& code, const std::string& arg) {
  return capture_program({"/usr/bin/python3", "-c", code, arg});
}
}  // namespace

TEST(Artifact, RoundTripAndProvenance) {
  fs::path path = scratch("a.h5");
  {
    ArtifactWriter w(path, prov());
    w.write("fragments/mass", std::vector<double>{1.0, 2.5}, "kg", "fragment mass");
    w.write("fragments/count", std::vector<std::int64_t>{3, 4}, "1", "test data");
    w.write_matrix("state/position", Matrix{{1, 2, 3, 4, 5, 6}, 2, 3}, "m", "test data");
    w.write_strings("species", {"H2O", "CO2"}, "test data");
    w.write_scalar("peak", 1700.0, "K", "test data");
    w.set_attribute("fragments", "note", "sorted by mass");
    w.set_attribute("/", "star_mass", 1e30, "kg");
    EXPECT_FALSE(fs::exists(path));  // nothing at the final name before commit
    w.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  ArtifactReader r(path, "tidalfrag.test", 2);
  EXPECT_EQ(r.read_doubles("fragments/mass"), (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(r.read_ints("fragments/count"), (std::vector<std::int64_t>{3, 4}));
  Matrix m = r.read_matrix("state/position");
  EXPECT_EQ(m.rows, 2u);
  EXPECT_EQ(m(1, 2), 6.0);
  EXPECT_EQ(r.read_strings("species"), (std::vector<std::string>{"H2O", "CO2"}));
  EXPECT_EQ(r.read_scalar("peak"), 1700.0);
  EXPECT_EQ(r.units("fragments/mass"), "kg");
  EXPECT_EQ(r.units("fragments/count"), "1");
  EXPECT_EQ(r.attribute("fragments", "note"), "sorted by mass");
  EXPECT_EQ(r.attribute_double("/", "star_mass"), 1e30);
  EXPECT_EQ(r.attribute("/", "software_name"), "tidalfrag");
  EXPECT_EQ(r.attribute("/", "input_hashes"), "dem:123");
  EXPECT_EQ(r.artifact_hash(), "fff");
  EXPECT_FALSE(r.attribute("/", "git_commit").empty());
  EXPECT_FALSE(r.attribute("/", "created").empty());
  EXPECT_TRUE(r.has("fragments/mass"));
  EXPECT_FALSE(r.has("fragments/spin"));
}

TEST(Artifact, EveryDatasetHasADescriptionAndEveryNumericAttributeItsUnit) {
  fs::path path = scratch("described.h5");
  {
    ArtifactWriter w(path, prov());
    EXPECT_THROW(w.write("x", std::vector<double>{1.0}, "m", ""), std::logic_error);
    EXPECT_THROW(w.write_strings("s", {"a"}, ""), std::logic_error);
    w.write("x", std::vector<double>{1.0}, "m", "a length");
    w.set_attribute("/", "k_N", 2e7, "N/m");
    w.set_attribute("run", "steps", std::int64_t{12}, "1");
    w.set_attribute("/", "stop_reason", "cap");
    w.commit();
  }
  ArtifactReader r(path);
  EXPECT_EQ(r.attribute("x", "description"), "a length");
  EXPECT_EQ(r.attribute_units("/", "k_N"), "N/m");
  EXPECT_EQ(r.attribute_units("run", "steps"), "1");
  EXPECT_EQ(r.attribute_units("/", "stop_reason"), "");  // strings carry no unit
  EXPECT_TRUE(r.attribute_is_numeric("/", "k_N"));
  EXPECT_FALSE(r.attribute_is_numeric("/", "stop_reason"));
  const auto names = r.attribute_names("/");
  for (const std::string expected : {"k_N", "k_N_units", "stop_reason", "schema_version", "schema_version_units"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
}

TEST(FragmentSelection, OneRuleAndOneSetOfKeysForEveryStage) {
  // Rows sorted by mass as dem.h5 is: a 2-sphere group under a 3-sphere rule, a light
  // fragment, bound and escaping ones.
  fs::path path = scratch("selection_dem.h5");
  {
    ArtifactWriter w(path, prov());
    w.write("fragments/mass", std::vector<double>{9e9, 5e9, 4e9, 3e9, 2e6, 1e5}, "kg", "test data");
    w.write("fragments/count", std::vector<std::int64_t>{900, 2, 400, 300, 12, 11}, "1", "test data");
    w.write("fragments/escaping", std::vector<std::int64_t>{0, 1, 1, 0, 1, 1}, "1", "test data");
    w.set_attribute("/", kFragmentMinSpheresAttribute, std::int64_t{3}, "1");
    w.commit();
  }
  ArtifactReader dem(path);
  using Rows = std::vector<std::size_t>;
  EXPECT_EQ(select_fragment_rows(dem, {}), (Rows{0, 2, 3, 4, 5}));  // row 1 is a group, not a fragment
  EXPECT_EQ(select_fragment_rows(dem, {true, 1e6}), (Rows{2, 4}));
  EXPECT_EQ(select_fragment_rows(dem, {false, 1e6, 2}), (Rows{0, 2}));  // the most massive first
  EXPECT_EQ(select_fragment_rows(dem, {}, [](std::size_t i) { return i != 0; }), (Rows{2, 3, 4, 5}));

  ConfigNode root = ConfigNode::load_string("fragments: {escaping_only: true, max_count: 3}\n", "sel.yaml");
  ConfigNode node = root.child("fragments");
  const FragmentSelection read = read_fragment_selection(node, FragmentSelection{false, 1e6, 8});
  EXPECT_TRUE(read.escaping_only);
  EXPECT_EQ(read.minimum_mass, 1e6);  // the stage's default
  EXPECT_EQ(read.max_count, 3);
  ConfigNode bad_root = ConfigNode::load_string("fragments: {selection: all}\n", "old.yaml");
  ConfigNode bad = bad_root.child("fragments");
  read_fragment_selection(bad, {});
  EXPECT_THROW(bad_root.check_all_used(), ConfigError);  // the old drift key is no longer read
}

TEST(Artifact, UncommittedWriterLeavesNothing) {
  fs::path path = scratch("b.h5");
  fs::path temp;
  {
    ArtifactWriter w(path, prov());
    w.write("x", std::vector<double>{1}, "m", "test data");
    temp = w.temporary_path();
    EXPECT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temp));
}

TEST(Artifact, ClearErrors) {
  fs::path path = scratch("c.h5");
  {
    ArtifactWriter w(path, prov());
    w.write("x", std::vector<double>{1}, "m", "test data");
    w.commit();
  }
  try {
    ArtifactReader r(path, "tidalfrag.dem", 1);
    FAIL();
  } catch (const ArtifactError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("tidalfrag.dem"), std::string::npos);
    EXPECT_NE(m.find("tidalfrag.test"), std::string::npos);
  }
  ArtifactReader r(path);
  try {
    r.read_doubles("fragments/mass");
    FAIL();
  } catch (const ArtifactError& e) {
    EXPECT_NE(std::string(e.what()).find("fragments/mass"), std::string::npos);
  }
  EXPECT_THROW(ArtifactReader(scratch("missing.h5")), ArtifactError);
}

TEST(Artifact, ReadableByH5dumpAndH5py) {
  fs::path path = scratch("d.h5");
  {
    ArtifactWriter w(path, prov());
    w.write("fragments/mass", std::vector<double>{1.0, 2.5}, "kg", "test data");
    w.commit();
  }
  const auto dump = capture_program({"/usr/bin/h5dump", "-H", path.string()});
  EXPECT_EQ(dump.result.exit_code, 0) << dump.result.error << dump.output;
  const auto py = python("import sys, h5py; f = h5py.File(sys.argv[1], 'r'); "
                         "assert f['fragments/mass'].attrs['units'] == 'kg'; "
                         "assert list(f['fragments/mass'][:]) == [1.0, 2.5]; "
                          "assert f.attrs['schema_name'] == 'tidalfrag.test'",
                         path.string());
  EXPECT_EQ(py.result.exit_code, 0) << py.result.error << py.output;
}

// A plain HDF5 file (h5py, no tidalfrag checksum block) with the right schema is read,
// unverified; the same bytes edited inside a sealed artifact fail its checksum.
TEST(Artifact, PlainHdf5FromH5pyIsReadUnverified) {
  fs::path path = scratch("plain.h5");
  const auto py = python("import sys, h5py; f = h5py.File(sys.argv[1], 'w'); "
                         "f.attrs['schema_name'] = 'tidalfrag.test'; f.attrs['schema_version'] = 1; "
                         "d = f.create_dataset('fragments/mass', data=[3.0, 4.0]); d.attrs['units'] = 'kg'",
                         path.string());
  ASSERT_EQ(py.result.exit_code, 0) << py.result.error << py.output;
  ArtifactReader r(path, "tidalfrag.test", 1);
  EXPECT_EQ(r.read_doubles("fragments/mass"), (std::vector<double>{3.0, 4.0}));

  fs::path sealed = scratch("sealed_then_edited.h5");
  {
    ArtifactWriter w(sealed, prov());
    w.write("fragments/mass", std::vector<double>{1.0, 2.5}, "kg", "test data");
    w.commit();
  }
  const auto edit = python("import sys, h5py; f = h5py.File(sys.argv[1], 'r+'); f['fragments/mass'][0] = 7.0",
                           sealed.string());
  ASSERT_EQ(edit.result.exit_code, 0) << edit.result.error << edit.output;
  try {
    ArtifactReader bad(sealed);
    FAIL() << "an edited sealed artifact must fail its checksum";
  } catch (const ArtifactError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

// Data that lives in another file is refused at open, naming the object: the cache
// identifies an input by this file's bytes, so a change to the other file would
// otherwise pass as "inputs unchanged" (docs/limits.md). A soft link stays inside the
// file and is read.
TEST(Artifact, DataInOtherFilesIsRefusedNamingTheObject) {
  const fs::path other = scratch("other_masses.h5");
  const fs::path raw = scratch("masses.bin");
  struct Case {
    std::string name, code, expected;
  };
  const std::string head =
      "import sys, h5py, numpy as np; other, raw = sys.argv[1].split('|')[1:]; "
      "f = h5py.File(sys.argv[1].split('|')[0], 'w'); f.attrs['schema_name'] = 'tidalfrag.test'; "
      "f.attrs['schema_version'] = 1; g = h5py.File(other, 'w'); g['mass'] = np.array([1.0, 2.0]); g.close(); ";
  const std::vector<Case> cases = {
      {"external_link.h5", head + "f['particles/mass'] = h5py.ExternalLink(other, 'mass')",
       "'/particles/mass' is an external link"},
      {"virtual.h5",
       head + "lay = h5py.VirtualLayout(shape=(2,), dtype='f8'); lay[:] = h5py.VirtualSource(other, 'mass', shape=(2,)); "
              "f.create_group('particles').create_virtual_dataset('mass', lay)",
       "'/particles/mass' is a virtual dataset"},
      {"external_raw.h5",
       head + "np.array([1.0, 2.0]).tofile(raw); "
              "f.create_dataset('particles/mass', shape=(2,), dtype='f8', external=[(raw, 0, 16)])",
       "'/particles/mass' keeps its data in external raw files"},
  };
  for (const auto& c : cases) {
    const fs::path path = scratch(c.name);
    const auto py = python(c.code, path.string() + "|" + other.string() + "|" + raw.string());
    ASSERT_EQ(py.result.exit_code, 0) << c.name << ": " << py.result.error << py.output;
    try {
      ArtifactReader r(path, "tidalfrag.test", 1);
      FAIL() << c.name << " was opened; its data lives in another file";
    } catch (const ArtifactError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
  const fs::path soft = scratch("soft_link.h5");
  const auto py = python(head + "f['particles/mass'] = np.array([3.0, 4.0]); f['alias'] = h5py.SoftLink('/particles/mass')",
                         soft.string() + "|" + other.string() + "|" + raw.string());
  ASSERT_EQ(py.result.exit_code, 0) << py.result.error << py.output;
  ArtifactReader r(soft, "tidalfrag.test", 1);
  EXPECT_EQ(r.read_doubles("alias"), (std::vector<double>{3.0, 4.0}));
}

// A column table (core/schema.hpp): one dataset per column, its values gathered over the
// rows in row order, each with its spec's unit and description; bools as 0/1 integers,
// vector accessors as an n_rows x width matrix, inside a group when one is given.
TEST(Artifact, ColumnTableWritesOneDatasetPerColumn) {
  struct Row {
    double mass;
    long long index;
    bool escaping;
    std::string name;
    std::vector<double> spin;
  };
  static const DatasetSpec mass{"bodies/mass", "kg", "mass"};
  static const DatasetSpec index{"bodies/index", "1", "row"};
  static const DatasetSpec escaping{"bodies/escaping", "1", "1: escapes"};
  static const DatasetSpec name{"bodies/name", "1", "name"};
  static const DatasetSpec spin{"bodies/spin", "rad/s", "n x 2"};
  const std::vector<Column<Row>> columns = {{mass, &Row::mass},
                                            {index, [](const Row& r) { return r.index; }},
                                            {escaping, &Row::escaping},
                                            {name, &Row::name},
                                            {spin, &Row::spin}};
  const std::vector<Row> rows = {{1.5, 7, true, "a", {1.0, 2.0}}, {2.5, -1, false, "b", {3.0, 4.0}}};
  const fs::path path = scratch("columns.h5");
  {
    ArtifactWriter w(path, prov());
    write_rows(w, rows, columns);
    write_rows(w, rows, {{mass, &Row::mass}}, "run_000");
    w.commit();
  }
  ArtifactReader r(path);
  EXPECT_EQ(r.read_doubles("bodies/mass"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(r.units("bodies/mass"), "kg");
  EXPECT_EQ(r.read_ints("bodies/index"), (std::vector<std::int64_t>{7, -1}));
  EXPECT_EQ(r.read_ints("bodies/escaping"), (std::vector<std::int64_t>{1, 0}));
  EXPECT_EQ(r.read_strings("bodies/name"), (std::vector<std::string>{"a", "b"}));
  const Matrix m = r.read_matrix("bodies/spin");
  EXPECT_EQ(m.rows, 2u);
  EXPECT_EQ(m.cols, 2u);
  EXPECT_EQ(m.data, (std::vector<double>{1.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(r.read_doubles("run_000/bodies/mass"), (std::vector<double>{1.5, 2.5}));
}

TEST(Artifact, ColumnTableRefusesRaggedMatrixRows) {
  struct Row {
    std::vector<double> v;
  };
  static const DatasetSpec v{"v", "1", "ragged"};
  const std::vector<Row> ragged = {Row{{1.0, 2.0}}, Row{{3.0}}};
  const std::vector<Column<Row>> columns = {{v, &Row::v}};
  ArtifactWriter w(scratch("ragged.h5"), prov());
  EXPECT_THROW(write_rows(w, ragged, columns), std::logic_error);
}
