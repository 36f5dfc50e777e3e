#pragma once
// The stage registry: every stage this build knows, in dependency order.
#include <memory>
#include <string>
#include <vector>

#include "core/stage.hpp"

namespace tidalfrag::pipeline {

// All stage names the scene format knows, built or not, in dependency order.
const std::vector<std::string>& all_stage_names();

// Fresh instances of the stages compiled into this build, in dependency order.
std::vector<std::unique_ptr<Stage>> make_available_stages();

// The stage that writes artifact `artifact` ("dem" -> "flyby"), empty if none.
std::string producer_of(const std::string& artifact);

}  // namespace tidalfrag::pipeline
