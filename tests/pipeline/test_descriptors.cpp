// One descriptor per stage and one contract per artifact (core/stage.hpp,
// core/schema.hpp): every stage of the build names its schema and summary, every file
// it writes is found by its schema name, and a file is checked against its contract.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/artifact.hpp"
#include "core/schema.hpp"
#include "pipeline/registry.hpp"
#include "pipeline/sweep_table.hpp"
#include "pipeline/runner.hpp"

namespace {

using namespace tidalfrag;
using namespace tidalfrag::pipeline;
namespace fs = std::filesystem;

TEST(StageDescriptors, EveryStageHasOneContractFoundByItsSchemaName) {
  const auto stages = make_available_stages();
  ASSERT_FALSE(stages.empty());
  std::set<std::string> names, schemas;
  for (const auto& stage : stages) {
    const StageDescriptor& d = stage->descriptor();
    EXPECT_TRUE(names.insert(d.name).second) << d.name;
    EXPECT_FALSE(d.description.empty()) << d.name;
    EXPECT_FALSE(d.sections.empty()) << d.name;
    ASSERT_NE(d.output.schema, nullptr) << d.name;
    EXPECT_NE(d.output.summary, nullptr) << d.name;
    EXPECT_NE(d.output.headlines, nullptr) << d.name;  // its columns of a sweep's table
    EXPECT_EQ(stage->schema_name(), "tidalfrag." + d.artifact) << d.name;
    EXPECT_EQ(find_schema(stage->schema_name()).producer, d.name);
    // The stage list of pipeline/CMakeLists.txt and the descriptors agree.
    EXPECT_EQ(producer_of(d.artifact), d.name);
    const auto& listed = all_stage_names();
    EXPECT_NE(std::find(listed.begin(), listed.end(), d.name), listed.end()) << d.name;
    EXPECT_TRUE(schemas.insert(d.output.schema->name).second) << d.output.schema->name;
    for (const ArtifactContract& side : d.side_outputs) {
      ASSERT_NE(side.schema, nullptr) << d.name;
      EXPECT_EQ(find_schema(side.schema->name).producer, d.name) << side.schema->name;
      EXPECT_TRUE(schemas.insert(side.schema->name).second) << side.schema->name;
    }
  }
  // Besides the stages' files, the one table `tidalfrag sweep` writes.
  EXPECT_EQ(find_schema(pipeline::kSweepTableSchema).producer, "sweep");
  schemas.insert(pipeline::kSweepTableSchema);
  const auto known = known_schema_names();
  EXPECT_EQ(std::set<std::string>(known.begin(), known.end()), schemas);
  EXPECT_EQ(find_schema("tidalfrag.no_such_schema").contract, nullptr);
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(TIDALFRAG_BINARY_DIR) / "test-out" / "descriptors";
  fs::create_directories(dir);
  return dir / name;
}

TEST(ArtifactSchema, AFileIsCheckedAgainstItsContract) {
  const DatasetSpec radius{"particles/radius", "m", "test radii", ValueRule::positive};
  const DatasetSpec speed{"particles/speed", "m/s", "test speeds", ValueRule::nonnegative};
  const ArtifactSchema schema{"tidalfrag.test",
                              1,
                              {radius, speed},
                              {radius, speed},
                              {{"body_radius", "m", "test radius", ValueRule::positive}}};
  const fs::path good = scratch("good.h5"), bad = scratch("bad.h5"), partial = scratch("partial.h5");
  auto make = [](const fs::path& path, auto fill) {
    Provenance p;
    p.schema_name = "tidalfrag.test";
    ArtifactWriter w(path, p);
    fill(w);
    w.commit();
  };
  make(good, [&](ArtifactWriter& w) {
    write(w, radius, std::vector<double>{1.0, 2.0});
    write(w, speed, std::vector<double>{0.0, 3.0});
    w.set_attribute("/", "body_radius", 100.0, "m");
  });
  // Through its spec a forbidden value is never written (issue 32 item 3); a foreign
  // writer (the raw call here) can still make such a file, which the reader refuses.
  {
    Provenance p;
    p.schema_name = "tidalfrag.test";
    ArtifactWriter w(scratch("refused.h5"), p);
    EXPECT_THROW(write(w, radius, std::vector<double>{1.0, std::nan("")}), ArtifactWriteError);
    EXPECT_THROW(write(w, radius, std::vector<double>{1.0, -2.0}), ArtifactWriteError);
  }
  make(bad, [&](ArtifactWriter& w) {
    w.write(radius.name, std::vector<double>{1.0, -2.0}, radius.units, radius.description);
    write(w, speed, std::vector<double>{0.0, 3.0});
  });
  make(partial, [&](ArtifactWriter& w) { write(w, radius, std::vector<double>{1.0}); });

  ArtifactReader g(good);
  EXPECT_EQ(first_missing_dataset(g, schema), "");
  EXPECT_NO_THROW(check_values(g, schema));
  EXPECT_EQ(g.units(radius.name), "m");  // written through the spec
  EXPECT_EQ(g.attribute(radius.name, "description"), "test radii");

  ArtifactReader b(bad);
  try {
    check_values(b, schema);
    FAIL() << "a negative radius passed";
  } catch (const ArtifactError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("particles/radius"), std::string::npos) << what;
    EXPECT_NE(what.find("element 1 is -2"), std::string::npos) << what;
    EXPECT_NE(what.find("1e-100 <= v <= 1e100"), std::string::npos) << what;
  }
  ArtifactReader p(partial);
  EXPECT_EQ(first_missing_dataset(p, schema), "particles/speed");
}

// An attribute written through its spec carries the spec's name and unit; a number that
// breaks the spec's rule is refused before anything is written, and a spec used for the
// other kind of value (a number through a unitless one, a string through one with a unit)
// is a programming error.
TEST(ArtifactSchema, AnAttributeIsWrittenThroughItsSpec) {
  const AttributeSpec radius{"body_radius", "m", "test radius", ValueRule::positive};
  const AttributeSpec steps{"steps", "1", "test count", ValueRule::nonnegative};
  const AttributeSpec reason{"stop_reason", "", "test text"};
  const fs::path path = scratch("attributes.h5");
  {
    Provenance p;
    p.schema_name = "tidalfrag.test";
    ArtifactWriter w(path, p);
    write_attribute(w, radius, 100.0);
    write_attribute(w, steps, std::int64_t{12});
    write_attribute(w, reason, std::string("converged"));
    try {
      write_attribute(w, radius, std::nan(""));
      FAIL() << "a NaN radius was written";
    } catch (const ArtifactWriteError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("body_radius"), std::string::npos) << what;
      EXPECT_NE(what.find("1e-100 <= v <= 1e100"), std::string::npos) << what;
    }
    EXPECT_THROW(write_attribute(w, steps, std::int64_t{-1}), ArtifactWriteError);
    EXPECT_THROW(write_attribute(w, reason, 1.0), std::logic_error);
    EXPECT_THROW(write_attribute(w, radius, std::string("100 m")), std::logic_error);
    w.commit();
  }
  ArtifactReader r(path);
  EXPECT_EQ(r.attribute_double("/", "body_radius"), 100.0);
  EXPECT_EQ(r.attribute("/", "body_radius_units"), "m");
  EXPECT_EQ(r.attribute_double("/", "steps"), 12.0);
  EXPECT_EQ(r.attribute("/", "stop_reason"), "converged");
}

}  // namespace
