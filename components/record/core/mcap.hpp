// MCAP recording files (https://mcap.dev/spec, major version 0): a writer for the recorder and
// a reader for the player and tools, in plain C++ with no third-party code. This header brings
// in both; a file that needs one side includes only its header:
//   mcap_format.hpp  the records, opcodes and constants both sides share, McapFormatError
//   mcap_writer.hpp  McapWriter (and the layout it produces)
//   mcap_reader.hpp  McapReader (read_all, scan, read_summary) and McapCursor
#pragma once

#include "components/record/core/mcap_format.hpp"  // IWYU pragma: export
#include "components/record/core/mcap_reader.hpp"  // IWYU pragma: export
#include "components/record/core/mcap_writer.hpp"  // IWYU pragma: export
