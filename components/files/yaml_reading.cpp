#include "components/files/yaml_reading.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <sstream>
#include <vector>

namespace ptg::files {

namespace {

constexpr std::size_t kNoKey = static_cast<std::size_t>(-1);

// Reported problems end the parse: the first is what a user can act on.
struct Refused {};

std::string hex_byte(unsigned char c) {
  constexpr char kHex[] = "0123456789abcdef";
  return {kHex[c >> 4U], kHex[c & 15U]};
}

// Checks done on the raw bytes, before yaml-cpp sees them: yaml-cpp 0.7 accepts invalid UTF-8
// and tabs where YAML forbids them.
bool check_text(const std::string& text, const std::string& file, Diagnostics& diags) {
  int line = 1;
  int column = 1;
  bool at_line_start = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {  // UTF-8 sequence: lead byte + continuation bytes
      const int length = (c & 0xE0U) == 0xC0U   ? 2
                         : (c & 0xF0U) == 0xE0U ? 3
                         : (c & 0xF8U) == 0xF0U ? 4
                                                : 0;
      bool valid = length != 0 && c >= 0xC2U && c <= 0xF4U && i + length <= text.size();
      for (int k = 1; valid && k < length; ++k) {
        valid = (static_cast<unsigned char>(text[i + k]) & 0xC0U) == 0x80U;
      }
      if (!valid) {
        diags.error({file, line, column}, "",
                    "not UTF-8: byte 0x" + hex_byte(c) + " starts no valid character",
                    "save the file as UTF-8");
        return false;
      }
      i += static_cast<std::size_t>(length - 1);
      ++column;
      at_line_start = false;
      continue;
    }
    if (c == '\n') {
      ++line;
      column = 1;
      at_line_start = true;
      continue;
    }
    if (at_line_start && c == '\t') {
      diags.error({file, line, column}, "", "tab in indentation: YAML indents with spaces only",
                  "replace the tab with spaces");
      return false;
    }
    if (c != ' ') at_line_start = false;
    ++column;
  }
  return true;
}

// The lines of `text` up to and including the one holding byte `pos`, without line breaks.
std::vector<std::string_view> lines_through(const std::string& text, std::size_t pos) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start <= text.size();) {
    const auto end = std::min(text.find('\n', start), text.size());
    lines.push_back(std::string_view(text).substr(start, end - start));
    if (end >= pos || end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

bool starts_with_marker(std::string_view line, std::string_view marker) {
  return line.substr(0, 3) == marker &&
         (line.size() == 3 || line[3] == ' ' || line[3] == '\r' || line[3] == '#');
}

// Walks the parser's events once before the tree is built: counts nodes as a reader walking the
// tree would meet them (an alias counts the whole anchored node again), the depth it would
// reach, and the documents. Throws Refused after reporting the first limit passed.
class Census final : public YAML::EventHandler {
 public:
  Census(const YamlDocument& positions, std::string_view what, const YamlLimits& limits,
         const std::string& text, Diagnostics& diags)
      : positions_(positions), what_(what), limits_(limits), text_(text), diags_(diags) {}

  std::map<std::size_t, SourceLocation> take_value_aliases() { return std::move(value_aliases_); }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ == 1) {
      first_document_ = mark;
      return;
    }
    report_second_document(mark);
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    node(mark, 1, 1, anchor, false);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    node(mark, 1, 1, anchor, false);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    const Anchored a = it == anchors_.end() ? Anchored{} : it->second;
    node(mark, a.nodes, a.depth, 0, true, a.name);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_name_ = name; }

 private:
  struct Anchored {
    std::string name;
    std::size_t nodes = 1;
    int depth = 1;
  };
  struct Open {
    bool is_map = false;
    bool expect_key = true;
    std::size_t key_pos = kNoKey;
    YAML::anchor_t anchor = 0;
    std::size_t nodes = 1;  // this collection and everything in it, aliases expanded
    int child_depth = 0;
  };

  void node(const YAML::Mark& mark, std::size_t nodes, int depth, YAML::anchor_t anchor, bool alias,
            const std::string& alias_name = {}) {
    place(mark, alias);
    count(mark, nodes, static_cast<int>(stack_.size()) + depth, alias, alias_name);
    if (anchor != 0) anchors_[anchor] = {anchor_name_, nodes, depth};
    add_to_parent(nodes, depth);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    place(mark, false);
    count(mark, 1, static_cast<int>(stack_.size()) + 1, false, {});
    Open o;
    o.is_map = is_map;
    o.anchor = anchor;
    if (anchor != 0) anchors_[anchor].name = anchor_name_;
    stack_.push_back(o);
  }

  void close() {
    const Open o = stack_.back();
    stack_.pop_back();
    if (o.anchor != 0) {
      auto& a = anchors_[o.anchor];
      a.nodes = o.nodes;
      a.depth = 1 + o.child_depth;
    }
    add_to_parent(o.nodes, 1 + o.child_depth);
  }

  // Keys and values alternate in a mapping; an alias in a value's place is remembered by the
  // offset of its key.
  void place(const YAML::Mark& mark, bool alias) {
    if (stack_.empty() || !stack_.back().is_map) return;
    auto& m = stack_.back();
    if (m.expect_key) {
      m.key_pos = static_cast<std::size_t>(mark.pos);
    } else if (alias && m.key_pos != kNoKey) {
      value_aliases_[m.key_pos] = positions_.at(mark);
    }
    m.expect_key = !m.expect_key;
  }

  void add_to_parent(std::size_t nodes, int depth) {
    if (stack_.empty()) return;
    stack_.back().nodes += nodes;
    stack_.back().child_depth = std::max(stack_.back().child_depth, depth);
  }

  void count(const YAML::Mark& mark, std::size_t nodes, int depth, bool alias,
             const std::string& alias_name) {
    total_ += nodes;
    if (depth <= limits_.max_nesting && total_ <= limits_.max_nodes) return;
    const std::string what_alias = "alias *" + alias_name;
    if (depth > limits_.max_nesting) {
      diags_.error(
          positions_.at(mark), "",
          (alias ? what_alias + " nests" : std::string("nested")) + " " + std::to_string(depth) +
              " levels deep, more than the " + std::to_string(limits_.max_nesting) + " a " +
              std::string(what_) + " may have",
          alias ? "write the nested part out instead of through aliases of aliases"
                : "a " + std::string(what_) + " needs a few levels; is this the right file?");
      throw Refused{};
    }
    if (total_ > limits_.max_nodes) {
      diags_.error(positions_.at(mark), "",
                   alias ? what_alias + " (" + std::to_string(nodes) +
                               " nodes) expands the document past " +
                               std::to_string(limits_.max_nodes) + " nodes"
                         : "more than " + std::to_string(limits_.max_nodes) +
                               " nodes: more than a " + std::string(what_) + " may hold",
                   alias ? "aliases of aliases multiply; write the values out" : "");
      throw Refused{};
    }
  }

  void report_second_document(const YAML::Mark& mark) {
    const auto where = positions_.at(mark);
    const std::string one = "a " + std::string(what_) + " is one YAML document";
    const auto lines = lines_through(text_, static_cast<std::size_t>(std::max(mark.pos, 0)));
    if (starts_with_marker(lines.back(), "---")) {
      diags_.error(where, "", "a second YAML document ('---'): " + one + ", the rest is ignored",
                   "remove the '---' line, or put the second document in a file of its own");
      throw Refused{};
    }
    for (auto line = lines.size() - 1; line >= 1; --line) {
      if (starts_with_marker(lines[line - 1], "...")) {
        diags_.error(where, "",
                     "text after the end-of-document marker '...' at line " + std::to_string(line) +
                         ": " + one + ", the rest is ignored",
                     "remove the '...' line or what follows it");
        throw Refused{};
      }
    }
    const auto first = positions_.at(first_document_);
    if (first.column > 1) {
      diags_.error(first, "",
                   "the first line is indented " + std::to_string(first.column - 1) +
                       " columns, so the document ends at line " + std::to_string(where.line) +
                       " (column " + std::to_string(where.column) +
                       ") and everything from there on is ignored",
                   "start the top-level keys at column 1");
      throw Refused{};
    }
    diags_.error(where, "", "a second YAML document: " + one + ", the rest is ignored",
                 "indent this line like the keys above it");
    throw Refused{};
  }

  const YamlDocument& positions_;
  std::string_view what_;
  const YamlLimits& limits_;
  const std::string& text_;
  Diagnostics& diags_;
  int documents_ = 0;
  YAML::Mark first_document_;
  std::vector<Open> stack_;
  std::map<YAML::anchor_t, Anchored> anchors_;
  std::string anchor_name_;
  std::size_t total_ = 0;
  std::map<std::size_t, SourceLocation> value_aliases_;
};

}  // namespace

SourceLocation YamlDocument::at(const YAML::Mark& mark) const {
  if (mark.is_null()) return {file_, 0, 0};
  const std::size_t pos = std::min(static_cast<std::size_t>(std::max(mark.pos, 0)), text_.size());
  const std::size_t newline = pos == 0 ? std::string::npos : text_.rfind('\n', pos - 1);
  const std::size_t start = newline == std::string::npos ? 0 : newline + 1;
  int column = 1;
  for (std::size_t i = start; i < pos; ++i) {
    if ((static_cast<unsigned char>(text_[i]) & 0xC0U) != 0x80U) ++column;
  }
  return {file_, mark.line + 1, column};
}

std::optional<SourceLocation> YamlDocument::alias_of_value(const YAML::Node& key) const {
  if (key.Mark().is_null()) return std::nullopt;
  const auto it = value_aliases_.find(static_cast<std::size_t>(key.Mark().pos));
  if (it == value_aliases_.end()) return std::nullopt;
  return it->second;
}

std::optional<YamlDocument> parse_yaml(std::string file, std::string text, std::string_view what,
                                       const YamlLimits& limits, Diagnostics& diagnostics) {
  if (text.size() > limits.max_bytes) {
    diagnostics.error({file, 0, 0}, "",
                      std::string(what) + " is longer than " + size_text(limits.max_bytes));
    return std::nullopt;
  }
  if (!check_text(text, file, diagnostics)) return std::nullopt;
  // The census needs positions before the document exists: a document without a tree yet.
  const YamlDocument positions(file, text, {}, {});
  Census census(positions, what, limits, text, diagnostics);
  YAML::Node root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(census)) {
    }
    root = YAML::Load(text);
  } catch (const Refused&) {
    return std::nullopt;
  } catch (const YAML::Exception& e) {
    diagnostics.error(positions.at(e.mark), "", "not valid YAML: " + e.msg,
                      text.find("{i}") != std::string::npos
                          ? "inside { } flow mappings, quote values that hold {i}: "
                            "\"kinect{i}/points\""
                          : "");
    return std::nullopt;
  }
  auto aliases = census.take_value_aliases();
  return YamlDocument(std::move(file), std::move(text), root, std::move(aliases));
}

std::optional<YamlDocument> read_yaml_file(const std::filesystem::path& file, std::string_view what,
                                           const YamlLimits& limits, Diagnostics& diagnostics) {
  auto text = read_config_file(file, limits.max_bytes, what, diagnostics);
  if (!text) return std::nullopt;
  return parse_yaml(file.string(), std::move(*text), what, limits, diagnostics);
}

ScalarKind scalar_kind(const YAML::Node& node) {
  if (node.IsNull()) return ScalarKind::kNull;
  if (!node.IsScalar() || node.Tag() != "?") return ScalarKind::kString;
  return plain_scalar_kind(node.Scalar());
}

}  // namespace ptg::files
