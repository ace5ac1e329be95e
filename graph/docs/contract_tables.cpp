#include "graph/docs/contract_tables.hpp"

#include <initializer_list>

namespace ptg::graph {

namespace {

constexpr std::string_view kOpen = "<!-- contract: ";
constexpr std::string_view kClose = "<!-- end contract -->";

// A cell: '|' would end it, a newline the row.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string limits_of(const component::ParamSpec& p) {
  std::string limits = component::range_text(p);
  for (std::size_t i = 0; i < p.choices.size(); ++i) {
    limits += (i == 0 ? "`" : ", `") + p.choices[i] + "`";
  }
  return limits;
}

}  // namespace

std::string contract_table(const component::Contract& c) {
  std::string out =
      "| | name | type | default | unit | range / choices | doc |\n"
      "|---|---|---|---|---|---|---|\n";
  const auto row = [&out](std::initializer_list<std::string> cells) {
    out += "|";
    for (const auto& text : cells) out += text.empty() ? " |" : " " + cell(text) + " |";
    out += "\n";
  };
  for (const auto& p : c.inputs()) {
    row({"in", "`" + p.name + "`", p.message_type + (p.required ? "" : " (optional)"), "", "", "",
         p.doc});
  }
  for (const auto& p : c.outputs()) {
    row({"out", "`" + p.name + "`", p.message_type, "", "", "", p.doc});
  }
  for (const auto& p : c.params()) {
    std::string value = "(required)";
    if (p.default_value) {
      value = component::to_string(*p.default_value);
      value = value.empty() ? std::string("\"\"") : "`" + value.append("`");
    }
    row({"param", "`" + p.name + "`", component::kind_name(p.kind), value, p.unit, limits_of(p),
         p.doc});
  }
  return out;
}

ContractBlocks refresh_contract_tables(std::string_view text, const component::Registry& registry) {
  ContractBlocks result;
  std::size_t line_number = 0;
  std::size_t at = 0;
  // Inside a block: its opening line's number and type; the generated table replaces the rest.
  std::size_t open_line = 0;
  bool inside = false;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::string_view line =
        text.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at);
    at = end == std::string_view::npos ? text.size() : end + 1;
    ++line_number;
    if (line.starts_with(kOpen)) {
      if (inside) {
        result.errors.push_back(std::to_string(line_number) +
                                ": a contract table opens inside "
                                "the one opened at line " +
                                std::to_string(open_line));
      }
      const auto close = line.find(" -->", kOpen.size());
      const std::string type(line.substr(kOpen.size(), close == std::string_view::npos
                                                           ? std::string_view::npos
                                                           : close - kOpen.size()));
      result.text += std::string(line) + "\n";
      inside = true;
      open_line = line_number;
      if (const auto* contract = registry.find(type); contract != nullptr) {
        result.text += contract_table(*contract);
        result.types.push_back(type);
      } else {
        result.errors.push_back(std::to_string(line_number) + ": no component type '" + type +
                                "' (ptgraph components lists them)");
      }
      continue;
    }
    if (line == kClose) {
      if (!inside) {
        result.errors.push_back(std::to_string(line_number) +
                                ": '<!-- end contract -->' without an opening marker");
      }
      inside = false;
    } else if (inside) {
      continue;  // the old table: replaced
    }
    result.text += std::string(line);
    if (end != std::string_view::npos) result.text += "\n";
  }
  if (inside) {
    result.errors.push_back(std::to_string(open_line) +
                            ": the contract table opened here is never closed ('" +
                            std::string(kClose) + "')");
  }
  return result;
}

}  // namespace ptg::graph
