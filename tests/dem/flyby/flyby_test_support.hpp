#pragma once
// Runs scene stages the way the pipeline does (configure every present section,
// check_all_used, run, commit), for the flyby tests.
#include <filesystem>
#include <functional>
#include <string>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"
#include "core/stage.hpp"
#include "dem/aggregate/aggregate_stage.hpp"
#include "dem/flyby/flyby_stage.hpp"
#include "tests/support/stage_names.hpp"

namespace flyby_test {

inline std::filesystem::path test_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(TIDALFRAG_BINARY_DIR) / "test_output" / name;
  std::filesystem::create_directories(d);
  return d;
}

// Runs `stage` ("aggregate" or "flyby") of the scene text; returns the artifact path.
// `follow_threads`: the stage's StageContext::follow_threads (none: a fixed count).
inline std::filesystem::path run_stage(const std::string& scene_text, const std::string& stage_name,
                                       const std::filesystem::path& dir, int threads = 1,
                                       std::function<int(int)> follow_threads = {}) {
  auto root = tidalfrag::ConfigNode::load_string(scene_text, "test_scene.yaml");
  const auto header = tidalfrag::read_scene_header(root, tidalfrag::stage_testing::program_stage_names());
  auto aggregate = tidalfrag::dem::make_aggregate_stage();
  auto flyby = tidalfrag::dem::make_flyby_stage();
  if (root.has("aggregate")) aggregate->configure(root, header);
  if (root.has("flyby")) flyby->configure(root, header);
  root.check_all_used();
  tidalfrag::Stage& stage = stage_name == "aggregate" ? *aggregate : *flyby;
  tidalfrag::StageContext ctx;
  ctx.scene = &header;
  ctx.output_dir = dir;
  ctx.threads = threads;
  ctx.follow_threads = std::move(follow_threads);
  ctx.inputs["aggregate"] = dir / "aggregate.h5";
  tidalfrag::Provenance p;
  p.schema_name = stage.schema_name();
  p.artifact_hash = stage_name + "-test";
  const auto path = dir / (stage.artifact() + ".h5");
  tidalfrag::ArtifactWriter w(path, p);
  stage.run(ctx, w);
  w.commit();
  return path;
}

namespace fs = std::filesystem;

// N = 250 with a soft contact (5% overlap at 5 cm/s) so the flyby takes seconds.
inline std::string tiny_scene(const fs::path& dir, const std::string& flyby_extra, const std::string& end_time = "2 h") {
  return "name: tiny_flyby_test\n"
         "stages: [aggregate, flyby]\n"
         "output_dir: " + dir.string() + "\n"
         "seed: 5\n"
         "threads: 1\n"
         "star: {mass: 0.5 M_sun, radius: 3.4e8 m}\n"
         "orbit: {periastron_distance: 3.5e8 m, eccentricity: 0.999999}\n"
         "aggregate:\n"
         "  count: 250\n"
         "  time_limit: 10\n"
         "flyby:\n"
         "  end_time: " + end_time + "\n"
         "  material: {preset: phi35, max_overlap_fraction: 0.05, expected_max_speed: 0.05}\n"
         "  integration: {steps_per_contact: 15, gravity_interval: 2, gravity_solver: direct}\n"
         "  exposure_interval: 20 min\n" + flyby_extra;
}

// One aggregate shared by all tests of this file.
// One aggregate per test executable (ctest may run executables in parallel).
inline fs::path shared_aggregate(const std::string& name) {
  const fs::path dir = test_dir(name);
  if (!fs::exists(dir / "aggregate.h5")) run_stage(tiny_scene(dir, ""), "aggregate", dir);
  return dir / "aggregate.h5";
}

inline fs::path fresh_dir(const std::string& name, const std::string& aggregate_name) {
  const fs::path aggregate = shared_aggregate(aggregate_name);
  const fs::path dir = test_dir(name);
  for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path());
  fs::copy_file(aggregate, dir / "aggregate.h5");
  return dir;
}

}  // namespace flyby_test

#include <atomic>
#include <chrono>
#include <csignal>
#include <functional>
#include <thread>

namespace flyby_test {

struct ResumePair {
  std::filesystem::path whole, cut;
  bool interrupted = false;
};

// Runs a short flyby with sintering and checkpoints whole in `whole`; in `cut` a second
// thread raises SIGINT once the first checkpoint exists, and the run is then resumed.
inline ResumePair interrupted_and_whole_runs(
    const std::function<std::string(const std::filesystem::path&, const std::string&)>& scene,
    const std::filesystem::path& whole, const std::filesystem::path& cut) {
  const std::string extra =
      "  effects: [self_gravity, friction, rolling, twisting, stellar_tide, sintering]\n"
      "  start_time: -1.5 h\n"
      "  sintering: {time: -1.2 h, cohesion_preset: C5.2}\n"
      "  checkpoint: {interval: 5 min}\n";
  ResumePair r{whole, cut, false};
  // Should SIGINT land after the stage restored its handlers, ignore it rather than die.
  const auto previous = std::signal(SIGINT, SIG_IGN);
  run_stage(scene(whole, extra), "flyby", whole);
  std::atomic<bool> done{false};
  std::thread interrupter([&] {
    const auto state = cut / "flyby_checkpoint" / "simulation.h5";  // renamed into place when complete
    while (!done && !std::filesystem::exists(state)) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (!done) std::raise(SIGINT);
  });
  try {
    run_stage(scene(cut, extra), "flyby", cut);
  } catch (const std::runtime_error& e) {
    r.interrupted = std::string(e.what()).find("interrupted") != std::string::npos &&
                    std::filesystem::exists(cut / "flyby_checkpoint" / "simulation.h5") &&
                    !std::filesystem::exists(cut / "dem.h5");
  }
  done = true;
  interrupter.join();
  std::signal(SIGINT, previous);
  if (r.interrupted) run_stage(scene(cut, extra), "flyby", cut);
  return r;
}

}  // namespace flyby_test
