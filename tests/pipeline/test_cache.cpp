// Stage registry, dependency order and the artifact cache, with stand-in stages so
// the logic is tested apart from the physics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "core/artifact.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/runner.hpp"

using namespace tidalfrag;
using namespace tidalfrag::pipeline;
namespace fs = std::filesystem;

namespace {

std::map<std::string, int>& run_counts() {
  static std::map<std::string, int> counts;
  return counts;
}

// A stage that records its runs and writes one number derived from its config.
class CountingStage : public Stage {
 public:
  CountingStage(std::string name, std::string artifact, std::vector<std::string> inputs,
                std::vector<std::string> optional = {})
      : name_(name), inputs_(inputs) {
    descriptor_.name = std::move(name);
    descriptor_.description = "stand-in";
    descriptor_.artifact = std::move(artifact);
    descriptor_.inputs = std::move(inputs);
    descriptor_.optional_inputs = std::move(optional);
    descriptor_.sections = {descriptor_.name};
  }
  const StageDescriptor& descriptor() const override { return descriptor_; }
  void configure(ConfigNode& root, const SceneHeader&) override {
    value_ = root.child(name_).quantity("value", dim::dimensionless, 1.0);
  }
  void run(const StageContext& context, ArtifactWriter& out) override {
    for (const auto& in : inputs_)
      if (!context.inputs.count(in)) throw std::runtime_error("input missing");
    ++run_counts()[name_];
    out.write("value", std::vector<double>{value_}, "1", "test data");
  }

 private:
  StageDescriptor descriptor_;
  std::string name_;
  std::vector<std::string> inputs_;
  double value_ = 0;
};

std::vector<std::unique_ptr<Stage>> stand_ins() {
  std::vector<std::unique_ptr<Stage>> s;
  s.push_back(std::make_unique<CountingStage>("aggregate", "aggregate", std::vector<std::string>{}));
  s.push_back(std::make_unique<CountingStage>("flyby", "dem", std::vector<std::string>{"aggregate"}));
  s.push_back(std::make_unique<CountingStage>("thermal", "thermal", std::vector<std::string>{},
                                              std::vector<std::string>{"dem"}));
  s.push_back(std::make_unique<CountingStage>("drift", "drift", std::vector<std::string>{},
                                              std::vector<std::string>{"dem"}));
  return s;
}

struct Scene {
  fs::path dir;
  fs::path file;
  explicit Scene(const std::string& tag) {
    dir = fs::temp_directory_path() / ("tidalfrag_cache_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    file = dir / "scene.yaml";
  }
  void write(double thermal_value, const std::string& stages = "[aggregate, flyby, thermal, drift]") {
    std::ofstream out(file);
    out << "stages: " << stages << "\n"
        << "output_dir: " << (dir / "out").string() << "\n"
        << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m}\n"
        << "aggregate: {value: 1}\nflyby: {value: 2}\nthermal: {value: " << thermal_value << "}\n"
        << "drift: {value: 4}\n";
  }
  std::vector<StageOutcome> run(const RunOptions& options = {}) {
    Plan plan = load_plan(file.string(), "", stand_ins());
    return run_plan(plan, options);
  }
};

std::map<std::string, std::string> statuses(const std::vector<StageOutcome>& o) {
  std::map<std::string, std::string> m;
  for (const auto& x : o) m[x.stage] = x.status;
  return m;
}

}  // namespace

TEST(Cache, UnchangedSceneRecomputesNothing) {
  Scene scene("unchanged");
  scene.write(3);
  run_counts().clear();
  auto first = scene.run();
  EXPECT_EQ(run_counts()["aggregate"], 1);
  EXPECT_EQ(run_counts()["drift"], 1);
  auto mtime = fs::last_write_time(scene.dir / "out" / "dem.h5");
  auto second = scene.run();
  for (const auto& [stage, status] : statuses(second)) EXPECT_EQ(status, "reused") << stage;
  EXPECT_EQ(run_counts()["aggregate"], 1);
  EXPECT_EQ(fs::last_write_time(scene.dir / "out" / "dem.h5"), mtime);
}

TEST(Cache, ChangingAThermalParameterRerunsOnlyThermal) {
  Scene scene("thermal");
  scene.write(3);
  run_counts().clear();
  scene.run();
  scene.write(3.5);
  auto s = statuses(scene.run());
  EXPECT_EQ(s["aggregate"], "reused");
  EXPECT_EQ(s["flyby"], "reused");
  EXPECT_EQ(s["thermal"], "ran");
  EXPECT_EQ(s["drift"], "reused");  // drift reads dem, not thermal
  EXPECT_EQ(run_counts()["thermal"], 2);
  EXPECT_EQ(run_counts()["flyby"], 1);
  ArtifactReader r(scene.dir / "out" / "thermal.h5");
  EXPECT_EQ(r.read_doubles("value")[0], 3.5);
}

TEST(Cache, UpstreamChangeRerunsDownstream) {
  Scene scene("upstream");
  scene.write(3);
  scene.run();
  std::string text;
  {
    std::ifstream in(scene.file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("flyby: {value: 2}"), 17, "flyby: {value: 9}");
  std::ofstream(scene.file) << text;
  auto s = statuses(scene.run());
  EXPECT_EQ(s["aggregate"], "reused");
  EXPECT_EQ(s["flyby"], "ran");
  EXPECT_EQ(s["thermal"], "ran");
  EXPECT_EQ(s["drift"], "ran");
}

TEST(Cache, OnlyWithMissingInputNamesIt) {
  Scene scene("missing");
  scene.write(3);
  RunOptions only;
  only.only = "flyby";
  try {
    scene.run(only);
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("aggregate.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  }
  only.only = "thermal";
  EXPECT_THROW(scene.run(only), UsageError);  // needs dem.h5
}

TEST(Cache, OnlyWithStaleInputSaysSo) {
  Scene scene("stale");
  scene.write(3);
  scene.run();
  std::string text;
  {
    std::ifstream in(scene.file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("aggregate: {value: 1}"), 21, "aggregate: {value: 5}");
  std::ofstream(scene.file) << text;
  RunOptions only;
  only.only = "flyby";
  try {
    scene.run(only);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("stale"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--from aggregate"), std::string::npos);
  }
}

TEST(Cache, OnlyAndFromAndForce) {
  Scene scene("only");
  scene.write(3);
  run_counts().clear();
  scene.run();
  RunOptions only;
  only.only = "thermal";
  auto s = statuses(scene.run(only));
  EXPECT_EQ(s["thermal"], "ran");
  EXPECT_EQ(s["flyby"], "skipped");
  RunOptions from;
  from.from = "flyby";
  s = statuses(scene.run(from));
  EXPECT_EQ(s["aggregate"], "skipped");
  EXPECT_EQ(s["flyby"], "ran");
  EXPECT_EQ(s["thermal"], "ran");
  RunOptions force;
  force.force = true;
  s = statuses(scene.run(force));
  for (const auto& [stage, status] : s) EXPECT_EQ(status, "ran") << stage;
  RunOptions bad;
  bad.only = "outgassing";
  EXPECT_THROW(scene.run(bad), UsageError);
}

TEST(Cache, InterruptedWriteLeavesNothingTrusted) {
  Scene scene("interrupted");
  scene.write(3);
  scene.run();
  // A crashed run leaves only a temporary file; the cache ignores it.
  fs::path stray = scene.dir / "out" / "thermal.h5.tmp-99999";
  std::ofstream(stray) << "partial";
  fs::remove(scene.dir / "out" / "thermal.h5");
  auto s = statuses(scene.run());
  EXPECT_EQ(s["thermal"], "ran");
  EXPECT_TRUE(fs::exists(scene.dir / "out" / "thermal.h5"));
}

TEST(Cache, ValidationCatchesTyposInEveryStageSection) {
  Scene scene("typo");
  scene.write(3, "[aggregate]");
  {
    std::ofstream out(scene.file, std::ios::app);
    out << "drift_extra: 1\n";
  }
  EXPECT_THROW(load_plan(scene.file.string(), "", stand_ins()), ConfigError);
}

// `inputs:` points a scene at an artifact another scene wrote (one settled aggregate
// for every Figure 1/2 scene): the flyby reads it, nothing is written over it, and a
// new aggregate there makes the flyby rerun.
TEST(Cache, SharedInputIsReadFromElsewhereAndTracked) {
  Scene producer("shared_producer");
  producer.write(3, "[aggregate]");
  producer.run();
  const fs::path shared = producer.dir / "out" / "aggregate.h5";
  ASSERT_TRUE(fs::exists(shared));

  Scene consumer("shared_consumer");
  auto write_consumer = [&] {
    std::ofstream out(consumer.file);
    out << "stages: [flyby]\n"
        << "output_dir: " << (consumer.dir / "out").string() << "\n"
        << "inputs: {aggregate: " << shared.string() << "}\n"
        << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 4.5e8 m}\n"
        << "flyby: {value: 2}\n";
  };
  write_consumer();
  run_counts().clear();
  EXPECT_EQ(statuses(consumer.run())["flyby"], "ran");
  EXPECT_FALSE(fs::exists(consumer.dir / "out" / "aggregate.h5"));
  EXPECT_EQ(statuses(consumer.run())["flyby"], "reused");

  // Rebuild the shared aggregate with another value: the consumer's flyby is stale.
  {
    std::ofstream out(producer.file);
    out << "stages: [aggregate]\noutput_dir: " << (producer.dir / "out").string() << "\n"
        << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m}\naggregate: {value: 7}\n";
  }
  producer.run();
  EXPECT_EQ(statuses(consumer.run())["flyby"], "ran");
  EXPECT_EQ(run_counts()["flyby"], 2);
  EXPECT_EQ(run_counts()["aggregate"], 1);
}

TEST(Cache, SharedInputAndItsProducerTogetherIsAnError) {
  Scene scene("shared_conflict");
  {
    std::ofstream out(scene.file);
    out << "stages: [aggregate, flyby]\noutput_dir: " << (scene.dir / "out").string() << "\n"
        << "inputs: {aggregate: elsewhere/aggregate.h5}\n"
        << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m}\n"
        << "aggregate: {value: 1}\nflyby: {value: 2}\n";
  }
  try {
    scene.run();
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "inputs.aggregate");
    EXPECT_NE(std::string(e.what()).find("also runs stage 'aggregate'"), std::string::npos) << e.what();
  }
}

// The parent body does not depend on the orbit (the real aggregate stage): scenes that
// differ only in the periastron distance or the star share the aggregate's cache hash.
TEST(Cache, AggregateHashIgnoresTheOrbit) {
  auto hash_of = [](const std::string& dp, const std::string& seed) {
    Scene scene("orbit_" + dp + "_" + seed);
    {
      std::ofstream out(scene.file);
      out << "stages: [aggregate]\noutput_dir: " << (scene.dir / "out").string() << "\nseed: " << seed << "\n"
          << "star: {mass: 0.5 M_sun}\norbit: {periastron_distance: " << dp << " m}\n"
          << "aggregate: {count: 100}\n";
    }
    return load_plan(scene.file.string()).find("aggregate")->config_hash;
  };
  EXPECT_EQ(hash_of("3.5e8", "1"), hash_of("6e8", "1"));
  EXPECT_NE(hash_of("3.5e8", "1"), hash_of("3.5e8", "2"));  // the seed still counts
}
