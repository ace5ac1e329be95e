// Graph files report with the diagnostics every file reader of ptgraph shares
// (components/files); graph code names them in its own namespace.
#pragma once

#include "components/files/diagnostics.hpp"

namespace ptg::graph {

using files::closest;
using files::Diagnostic;
using files::Diagnostics;
using files::format;
using files::read_config_file;
using files::Severity;
using files::SourceLocation;
using files::suggestion;

}  // namespace ptg::graph
