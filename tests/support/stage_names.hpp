#pragma once
// The stage names the scene format knows, in dependency order, as the program lists them
// (`tidalfrag stages --json`): the stage helpers read scenes with the program's list
// instead of keeping a copy that falls behind when a stage is added. Test helper only.
#include <regex>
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
    std::vector<std::string> found;
    static const std::regex name_field(R"re("name":\s*"([^"]+)")re");
    for (std::sregex_iterator it(listed.output.begin(), listed.output.end(), name_field), end; it != end; ++it)
      found.push_back((*it)[1]);
    return found;
  }();
  return names;
}

}  // namespace tidalfrag::stage_testing
