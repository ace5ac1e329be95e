// The parts of a program's manual that its option tables and exit statuses write: each
// command's page (`PROGRAM COMMAND --help`), its entry under the program's COMMANDS, and the
// EXIT STATUS section.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "tools/cli/exit_codes.hpp"
#include "tools/cli/options.hpp"

namespace ptg::cli {

// "    0   success; ..." per status, wrapped under `indent` spaces.
std::string exit_status_text(std::span<const exit_status::Meaning> meanings, int indent);

// A command's entry under its program's COMMANDS: "NAME OPERANDS" after `indent` spaces, then
// its description and its options (without --help) after `indent` + 4.
std::string command_entry(const OptionTable& table, int indent);

// The page of one command: NAME, SYNOPSIS, DESCRIPTION, OPTIONS, EXIT STATUS and SEE ALSO
// (`see_also`, e.g. "ptgraph --help: every command").
std::string command_page(const OptionTable& table,
                         std::span<const exit_status::Meaning> exit_statuses,
                         std::string_view see_also);

}  // namespace ptg::cli
