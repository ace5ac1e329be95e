// Scenario files (configs/scenarios/*.yaml) read into a sim::Scenario. Every problem is reported
// with the file's line and column, all of them in one pass, not the first only. YAML stays here,
// outside the plain-C++ core.
#pragma once

#include <filesystem>
#include <string>

#include "components/files/diagnostics.hpp"
#include "components/sim/core/scenario.hpp"

namespace ptg::sim {

// Parses and checks a scenario file. Errors go to `diagnostics` (file:line:column); the result is
// meaningful only when no error was added.
Scenario load_scenario(const std::filesystem::path& file, files::Diagnostics& diagnostics);
// The same from text (tests), with `file` used in messages.
Scenario parse_scenario(const std::string& text, const std::string& file,
                        files::Diagnostics& diagnostics);

// Loads or throws std::runtime_error carrying every diagnostic (components use it at start).
Scenario load_scenario_or_throw(const std::filesystem::path& file);

}  // namespace ptg::sim
