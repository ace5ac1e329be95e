#include "idl/msgs/schema.hpp"

#include <sstream>

namespace ptg::msgs {

const std::string& catalog_idl_schema() {
  static const std::string schema = [] {
    std::string out;
    const auto& files = catalog_idl_files();
    // common.idl defines what the others include: it goes first.
    for (const bool common : {true, false}) {
      for (const auto& [name, text] : files) {
        if ((name == "common.idl") != common) continue;
        out += "// ---- " + std::string(name) + "\n";
        std::istringstream lines{std::string(text)};
        for (std::string line; std::getline(lines, line);) {
          if (!line.empty() && line.front() == '#') continue;
          out += line + "\n";
        }
      }
    }
    return out;
  }();
  return schema;
}

std::string schema_name(std::string_view short_type_name) {
  return "ptg::msg::" + std::string(short_type_name);
}

}  // namespace ptg::msgs
