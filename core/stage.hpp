#pragma once
// The stage contract (docs/architecture.md): a stage has a name, the
// artifacts it reads, the scene sections it reads, and run(inputs, config) ->
// artifact. Stages never call each other; they talk only through artifacts.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"
#include "core/schema.hpp"

namespace tidalfrag {

struct StageContext {
  const SceneHeader* scene = nullptr;
  std::filesystem::path output_dir;
  // Input artifact name ("dem", "thermal", ...) -> path of the committed file.
  // Optional inputs that do not exist are absent from the map.
  std::map<std::string, std::filesystem::path> inputs;
  int threads = 1;
  // A long stage (the flyby) asks it between steps for the thread count to run on from
  // now on, giving the count it runs on (cheap: it looks at the machine's load every
  // 30 s of wall time; pipeline/thread_policy.hpp load_follower). Empty: the count stays
  // `threads` (OMP_NUM_THREADS or `threads: 1` fixes it, or no runner set it).
  std::function<int(int)> follow_threads;
  // `tidalfrag run --resume-across-builds`: a long stage may continue a checkpoint that
  // another build wrote (the result is then not bit for bit one build's).
  bool resume_across_builds = false;

  // A scene error a stage finds while it runs (an input the scene's settings need is
  // missing, two settings disagree): exit 2, reported at `key_path`'s line of the scene.
  [[noreturn]] void scene_error(const std::string& key_path, const std::string& message) const {
    throw ConfigError(scene ? scene->file : std::string("scene"), 0, 0, key_path, message);
  }
};

// What a stage will need, estimated from its configuration and inputs before it runs
// (docs/limits.md "Resource estimates"); the runner refuses a stage whose estimate is
// above the memory budget, naming `key`.
struct ResourceEstimate {
  double memory_bytes = 0.0;  // peak resident memory; 0: not estimated
  std::string key;            // the scene key that sets the size, e.g. "aggregate.count"
  std::string detail;         // how the estimate was made, for the message
  // Work, for the CPU-time budget (limits.max_cpu_hours): core-seconds; 0: not estimated.
  double cpu_seconds = 0.0;
  std::string work_keys;      // the scene keys that set the work
  std::string work_detail;    // how it was estimated
};

// One file a stage writes and its contract: the schema (core/schema.hpp; null for a
// stand-in, which then writes "tidalfrag.<artifact>" version 1) and a few lines of
// physics for `tidalfrag info`, the run summary and the report (null: none).
// One headline figure of an artifact: a column of a sweep's combined table
// (<sweep output_dir>/sweep_table.csv), named "<artifact>.<name>". NaN where the
// artifact has nothing to say (no fragment of 1e6 kg has a c/a).
struct Headline {
  std::string name;         // "escaping_mass_fraction"
  double value = 0.0;
  std::string unit;         // "1", "K", "m/s"
  std::string description;  // one line, for the table's HDF5 copy
};

struct ArtifactContract {
  const ArtifactSchema* schema = nullptr;
  std::string (*summary)(const ArtifactReader&) = nullptr;
  std::vector<Headline> (*headlines)(const ArtifactReader&) = nullptr;  // null: no sweep columns
};

// The plot script `tidalfrag report` runs on a stage's artifact: a file of the plot
// scripts' folder (scripts/) and its arguments, in which "{artifact}" stands for the
// artifact's path and "{plots}" for the folder the PNGs go to. No script: no plot.
struct PlotScript {
  std::string script;  // "plot_thermal.py"
  std::vector<std::string> arguments = {"{artifact}", "{plots}"};
};

// A command a stage adds to `tidalfrag` (the flyby's `fragments`): `tidalfrag NAME
// SCENE INPUT [-o FILE] [--print] [--set ...] [--unset ...]`, run by the stage as the
// scene configures it (Stage::run_command). The pipeline wires it from this entry
// alone: no stage is known to it by name.
struct StageCommand {
  std::string name;         // "fragments"
  std::string description;  // one line for `tidalfrag --help`
  std::string input_help;   // what INPUT is
  std::string output_help;  // what -o writes, and where it goes without -o
  std::string print_help;   // what --print prints; empty: the command has no --print
};

struct StageCommandRequest {
  std::filesystem::path input;
  std::filesystem::path output;  // empty: the command's default place
  bool print = false;
};

// What a stage is, in one constant beside its run() (docs/architecture.md, "Stage
// contract"): everything the pipeline needs to plan, cache, verify and summarise it.
struct StageDescriptor {
  std::string name;         // "thermal"
  std::string description;  // one line for `tidalfrag stages`
  std::string artifact;     // output artifact name, file <name>.h5
  std::vector<std::string> inputs;           // required artifacts
  std::vector<std::string> optional_inputs;  // used if present
  std::vector<std::string> sections;         // scene keys read, e.g. {"thermal"}
  // Shared top-level sections the result depends on (part of the cache hash). The
  // parent body does not depend on the orbit it will fly, so one aggregate serves
  // every scene that shares its section and seed.
  std::vector<std::string> header_sections = {"star", "orbit", "seed"};
  std::vector<std::string> effects;  // known effect names
  // Dotted keys of its sections that cannot change its result ("flyby.checkpoint": when
  // checkpoints are written, since a resume is bit-exact): left out of its cache key and
  // of the key a checkpoint is resumed by.
  std::vector<std::string> result_neutral_keys;
  ArtifactContract output;           // <artifact>.h5
  PlotScript plot;                   // what `tidalfrag report` draws of <artifact>.h5
  // A scene that builds this stage's artifact on its own, named when another scene's
  // `inputs.<artifact>` does not exist yet ("configs/aggregate_paper.yaml"); may be empty.
  std::string example_scene;
  // Files the stage writes beside its artifact that `tidalfrag info` and `verify` read
  // too (the flyby's snapshots, checkpoint and `tidalfrag fragments` tables).
  std::vector<ArtifactContract> side_outputs;
  std::vector<StageCommand> commands;  // its own subcommands of `tidalfrag`
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual const StageDescriptor& descriptor() const = 0;

  const std::string& name() const { return descriptor().name; }
  const std::string& description() const { return descriptor().description; }
  const std::string& artifact() const { return descriptor().artifact; }
  const std::vector<std::string>& inputs() const { return descriptor().inputs; }
  const std::vector<std::string>& optional_inputs() const { return descriptor().optional_inputs; }
  const std::vector<std::string>& sections() const { return descriptor().sections; }
  const std::vector<std::string>& header_sections() const { return descriptor().header_sections; }
  const std::vector<std::string>& effects() const { return descriptor().effects; }
  const std::vector<std::string>& result_neutral_keys() const { return descriptor().result_neutral_keys; }
  // Schema stamped on the artifact; readers check it.
  std::string schema_name() const {
    const ArtifactSchema* s = descriptor().output.schema;
    return s ? s->name : "tidalfrag." + artifact();
  }
  int schema_version() const {
    const ArtifactSchema* s = descriptor().output.schema;
    return s ? s->version : 1;
  }

  // Parses and validates the stage's sections (throws ConfigError). Called for every
  // stage whose section is present, whether it runs or not, so typos are caught.
  virtual void configure(ConfigNode& root, const SceneHeader& scene) = 0;

  // Before run(): the memory it will take (default: not estimated).
  virtual ResourceEstimate estimate(const StageContext&) const { return {}; }

  // Runs the stage; writes datasets into `out` (provenance is set by the caller,
  // which commits the file on success).
  virtual void run(const StageContext& context, ArtifactWriter& out) = 0;

  // One of descriptor().commands, on the stage as configure() left it; returns what
  // the command prints. A stage without commands never gets called.
  virtual std::string run_command(const std::string& name, const StageCommandRequest& request) const {
    (void)request;
    throw std::logic_error("stage '" + this->name() + "' has no command '" + name + "'");
  }
};

}  // namespace tidalfrag
