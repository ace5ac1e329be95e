#include "tools/ptgraph/graph_commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/docs/contract_tables.hpp"
#include "graph/plan/dot.hpp"
#include "graph/schema/schema.hpp"
#include "tools/cli/exit_codes.hpp"

namespace ptg::tools {

namespace {

namespace exit_status = cli::exit_status;

using Checked = graph::CheckedGraph;

Checked check(const std::filesystem::path& file) {
  return graph::check_graph_file(file, component::builtin_registry());
}

// The one FILE operand of `command`, checked to be a readable file; nothing after it.
bool graph_file_arg(const std::vector<std::string>& args, const std::string& command,
                    std::filesystem::path& file, int& status) {
  if (args.empty()) {
    status = usage_error(command + ": missing graph FILE", command);
    return false;
  }
  if (args.size() > 1) {
    status = usage_error(command + ": unexpected argument '" + args[1] + "'", command);
    return false;
  }
  file = std::filesystem::path(args[0]);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    std::cerr << "ptgraph: " << file.string() << ": no such file\n";
    status = exit_status::kUsage;
    return false;
  }
  if (std::filesystem::is_directory(file, ec)) {
    std::cerr << "ptgraph: " << file.string() << ": is a directory, expected a graph file\n";
    status = exit_status::kUsage;
    return false;
  }
  return true;
}

std::string summary(const Checked& c) {
  char line[256];
  const auto n = [](std::size_t count, const char* what) {
    return std::to_string(count) + " " + what + (count == 1 ? "" : "s");
  };
  std::snprintf(line, sizeof line, "%s on %s, %s, LAN %.1f of %.0f Mbit/s",
                n(c.graph.components.size(), "component").c_str(),
                n(c.graph.hosts.size(), "host").c_str(), n(c.graph.topics.size(), "topic").c_str(),
                c.plan.lan_mbit_per_second, c.plan.budget_mbit_per_second);
  return line;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct PipeCloser {
  void operator()(FILE* f) const { pclose(f); }
};

}  // namespace

int usage_error(const std::string& what, std::string_view command) {
  std::cerr << "ptgraph: " << what << "\nTry 'ptgraph " << command << (command.empty() ? "" : " ")
            << "--help'.\n";
  return exit_status::kUsage;
}

int validate_command(const ValidateOptions& /*options: --help only*/, const cli::ParsedArgs& args) {
  std::filesystem::path file;
  int status = exit_status::kSuccess;
  if (!graph_file_arg(args.operands(), "validate", file, status)) return status;
  const auto c = check(file);
  std::cerr << c.diagnostics.format();
  if (c.diagnostics.has_errors()) {
    std::cerr << file.string() << ": invalid: " << c.diagnostics.errors() << " error(s), "
              << c.diagnostics.warnings() << " warning(s)\n";
    return exit_status::ptgraph::kInvalidGraph;
  }
  std::cout << file.string() << ": valid: " << summary(c);
  if (c.diagnostics.warnings() != 0) std::cout << ", " << c.diagnostics.warnings() << " warning(s)";
  std::cout << "\n";
  return exit_status::kSuccess;
}

int plan_command(const PlanOptions& options, const cli::ParsedArgs& args) {
  std::filesystem::path file;
  int status = exit_status::kSuccess;
  if (!graph_file_arg(args.operands(), "plan", file, status)) return status;
  const auto c = check(file);
  std::cerr << c.diagnostics.format();
  std::cout << (args.has(options.json) ? graph::plan_json(c.plan) : graph::plan_table(c.plan));
  return c.diagnostics.has_errors() ? exit_status::ptgraph::kInvalidGraph : exit_status::kSuccess;
}

int dot_command(const DotOptions& options, const cli::ParsedArgs& args) {
  const bool svg = args.has(options.svg);
  const std::string out_file = args.get(options.out).value_or("").string();
  std::filesystem::path file;
  int status = exit_status::kSuccess;
  if (!graph_file_arg(args.operands(), "dot", file, status)) return status;
  const auto c = check(file);
  std::cerr << c.diagnostics.format();
  // An invalid graph is drawn too: its forbidden crossings are what the picture is for.
  const int result =
      c.diagnostics.has_errors() ? exit_status::ptgraph::kInvalidGraph : exit_status::kSuccess;
  const std::string dot = graph::to_dot(c.graph, c.plan);
  if (!svg) {
    if (out_file.empty()) {
      std::cout << dot;
    } else {
      std::ofstream(out_file) << dot;
    }
    return result;
  }
  if (!on_path("dot")) {
    std::cerr << "ptgraph: --svg needs Graphviz's dot, which is not installed.\n"
                 "  Install it with: apt-get install graphviz   (or drop --svg and render the\n"
                 "  printed DOT text elsewhere)\n";
    return exit_status::kUsage;
  }
  const std::string command =
      "dot -Tsvg" + (out_file.empty() ? std::string() : " -o " + shell_quoted(out_file));
  std::cout.flush();
  const std::unique_ptr<FILE, PipeCloser> pipe(popen(command.c_str(), "w"));
  if (!pipe || std::fwrite(dot.data(), 1, dot.size(), pipe.get()) != dot.size()) {
    std::cerr << "ptgraph: cannot run '" << command << "'\n";
    return exit_status::kUsage;
  }
  return result;
}

int schema_command(const SchemaOptions& /*options: --help only*/, const cli::ParsedArgs& args) {
  if (!args.operands().empty()) {
    return usage_error("schema: unexpected argument '" + args.operands()[0] + "'", "schema");
  }
  std::cout << graph::graph_json_schema(component::builtin_registry());
  return exit_status::kSuccess;
}

namespace {

// `components --readme FILE...`: each README's contract tables regenerated, or with --check
// compared.
int refresh_readmes(const std::vector<std::string>& files, bool check_only) {
  if (files.empty()) return usage_error("components: --readme needs README FILEs", "components");
  bool differs = false;
  bool failed = false;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      std::cerr << file << ": cannot read\n";
      failed = true;
      continue;
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto refreshed = graph::refresh_contract_tables(text, component::builtin_registry());
    for (const auto& e : refreshed.errors) std::cerr << file << ":" << e << "\n";
    if (!refreshed.errors.empty()) {
      failed = true;
      continue;
    }
    if (refreshed.text == text) continue;
    differs = true;
    if (check_only) {
      std::cerr << file << ": a contract table differs from its contract\n";
      continue;
    }
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << refreshed.text;
    if (!out) {
      std::cerr << file << ": cannot write\n";
      failed = true;
      continue;
    }
    std::cout << file << ": " << refreshed.types.size() << " table(s) refreshed\n";
  }
  if (failed) return exit_status::kUsage;
  return check_only && differs ? exit_status::ptgraph::kReadmeDiffers : exit_status::kSuccess;
}

}  // namespace

int components_command(const ComponentsOptions& options, const cli::ParsedArgs& args) {
  if (args.has(options.readme)) return refresh_readmes(args.operands(), args.has(options.check));
  if (!args.operands().empty()) {
    return usage_error("components: unexpected argument '" + args.operands()[0] + "'",
                       "components");
  }
  const bool markdown = args.has(options.markdown);
  const auto& registry = component::builtin_registry();
  for (const auto& type : registry.types()) {
    const auto& c = *registry.find(type);
    const std::string state =
        c.runnable() ? "runnable" : "not runnable: " + c.not_runnable_reason();
    if (markdown) {
      std::cout << "### `" << c.type() << "`\n\n"
                << c.doc() << " (" << state << ")\n\n"
                << graph::contract_table(c) << "\n";
      continue;
    }
    std::cout << c.type() << "  (" << state << ")\n    " << c.doc() << "\n";
    auto port_line = [&](const char* dir, const component::PortSpec& p) {
      const std::string opt = (std::string(dir) == "in" && !p.required) ? " (optional)" : "";
      std::cout << "    " << dir << "  " << p.name << ": " << p.message_type << opt << "  -- "
                << p.doc << "\n";
    };
    for (const auto& p : c.inputs()) port_line("in", p);
    for (const auto& p : c.outputs()) port_line("out", p);
    for (const auto& p : c.params()) {
      std::string limits = component::range_text(p);
      for (std::size_t i = 0; i < p.choices.size(); ++i) limits += (i ? "|" : "") + p.choices[i];
      const std::string def =
          p.default_value ? component::to_string(*p.default_value) : "(required)";
      std::cout << "    param " << p.name << ": " << component::kind_name(p.kind) << " = " << def
                << (p.unit.empty() ? "" : " " + p.unit)
                << (limits.empty() ? "" : "  [" + limits + "]") << "  -- " << p.doc << "\n";
    }
    std::cout << "\n";
  }
  return exit_status::kSuccess;
}

}  // namespace ptg::tools
