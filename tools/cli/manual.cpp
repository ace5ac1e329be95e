#include "tools/cli/manual.hpp"

#include "tools/cli/text.hpp"

namespace ptg::cli {

std::string exit_status_text(std::span<const exit_status::Meaning> meanings, int indent) {
  std::string out;
  for (const auto& m : meanings) {
    std::string head =
        std::string(static_cast<std::size_t>(indent), ' ') + std::to_string(m.status);
    head.resize(static_cast<std::size_t>(indent) + 4, ' ');
    out += wrap_words(split_words(m.text), head, indent + 4, kPageWidth);
  }
  return out;
}

std::string command_entry(const OptionTable& table, int indent) {
  const auto& info = table.info();
  std::string out = std::string(static_cast<std::size_t>(indent), ' ') + info.command;
  if (!info.operands.empty()) out += " " + info.operands;
  out += "\n" + indented(info.description, indent + 4);
  const std::string options = table.options_text(indent + 4, kPageWidth, /*with_help=*/false);
  if (!options.empty()) out += "\n" + options;
  return out;
}

std::string command_page(const OptionTable& table,
                         std::span<const exit_status::Meaning> exit_statuses,
                         std::string_view see_also) {
  const auto& info = table.info();
  const std::string name = info.command.empty() ? info.program : info.program + " " + info.command;
  std::string page = "NAME\n    " + name + " - " + info.summary + "\n\n";
  page += "SYNOPSIS\n" + table.synopsis(4, kPageWidth) + "\n";
  page += "DESCRIPTION\n" + indented(info.description, 4) + "\n";
  page += "OPTIONS\n" + table.options_text(4, kPageWidth) + "\n";
  page += "EXIT STATUS\n" + exit_status_text(exit_statuses, 4);
  if (!see_also.empty()) page += "\nSEE ALSO\n    " + std::string(see_also) + "\n";
  return page;
}

}  // namespace ptg::cli
