#pragma once
// The stage names the scene format knows, in dependency order, as the program lists them
// (`tidalfrag stages --json`): the stage helpers read scenes with the program's list
// instead of keeping a copy that falls behind when a stage is added. Test helper only.
#include <stdexcept>
#include <string>
#include <vector>

#include "core/subprocess.hpp"

namespace tidalfrag::stage_testing {

inline const std::vector<std::string>& program_stage_names() {
  static const std::vector<std::string> names = [] {
    const std::string program = std::string(TIDALFRAG_BINARY_DIR) + "/tidalfrag";
    const ProgramOutput listed = capture_program({program, "stages", "--json"});
    if (!listed.result.started || listed.result.exit_code != 0)
      throw std::runtime_error(program + " stages --json failed: build the tidalfrag target first\n" + listed.output);
    // Every "name": "<value>" of the listing, in order (no <regex>: GCC 12 warns inside it at -O1).
    std::vector<std::string> found;
    const std::string& text = listed.output;
    const std::string key = "\"name\"";
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + key.size())) {
      std::size_t i = at + key.size();
      while (i < text.size() && (text[i] == ' ' || text[i] == ':')) ++i;
      if (i >= text.size() || text[i] != '"') continue;
      const std::size_t close = text.find('"', i + 1);
      if (close == std::string::npos) break;
      found.push_back(text.substr(i + 1, close - i - 1));
    }
    return found;
  }();
  return names;
}

}  // namespace tidalfrag::stage_testing
