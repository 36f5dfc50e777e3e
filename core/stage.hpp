#pragma once
// The stage contract (docs/architecture.md): a stage has a name, the
// artifacts it reads, the scene sections it reads, and run(inputs, config) ->
// artifact. Stages never call each other; they talk only through artifacts.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"

namespace tidalfrag {

struct StageContext {
  const SceneHeader* scene = nullptr;
  std::filesystem::path output_dir;
  // Input artifact name ("dem", "thermal", ...) -> path of the committed file.
  // Optional inputs that do not exist are absent from the map.
  std::map<std::string, std::filesystem::path> inputs;
  int threads = 1;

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

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string name() const = 0;            // "thermal"
  virtual std::string description() const = 0;     // one line for `tidalfrag stages`
  virtual std::string artifact() const = 0;        // output artifact name, file <name>.h5
  virtual std::vector<std::string> inputs() const { return {}; }           // required
  virtual std::vector<std::string> optional_inputs() const { return {}; }  // used if present
  virtual std::vector<std::string> sections() const = 0;  // scene keys read, e.g. {"thermal"}
  // Shared top-level sections the result depends on (part of the cache hash). The
  // parent body does not depend on the orbit it will fly, so one aggregate serves
  // every scene that shares its section and seed.
  virtual std::vector<std::string> header_sections() const { return {"star", "orbit", "seed"}; }
  virtual std::vector<std::string> effects() const { return {}; }          // known effect names
  // Schema stamped on the artifact; readers check it.
  virtual std::string schema_name() const { return "tidalfrag." + artifact(); }
  virtual int schema_version() const { return 1; }

  // Parses and validates the stage's sections (throws ConfigError). Called for every
  // stage whose section is present, whether it runs or not, so typos are caught.
  virtual void configure(ConfigNode& root, const SceneHeader& scene) = 0;

  // Before run(): the memory it will take (default: not estimated).
  virtual ResourceEstimate estimate(const StageContext&) const { return {}; }

  // Runs the stage; writes datasets into `out` (provenance is set by the caller,
  // which commits the file on success).
  virtual void run(const StageContext& context, ArtifactWriter& out) = 0;
};

}  // namespace tidalfrag
