// Build-time generator: reads the message catalog (our IDL subset) and writes a C++ header that
// lists, for every struct, its fields in declaration order, and for every enum, its enumerators.
// The printer, the random generators of the round-trip tests and the type registry are all
// written once, generically, over that list, so the IDL stays the one source of truth.
//
// Usage: ptg_reflect_gen OUT_DIR INCLUDE_PREFIX FILE.idl...
// writes OUT_DIR/reflect.hpp (field lists, enum names, type lists) and OUT_DIR/pubsub_traits.hpp
// (type -> fastddsgen PubSubType, for graph/ only).
// The accepted subset: modules, structs, enums, fields of any type with optional array
// dimensions, // and /* */ comments, and preprocessor lines (skipped). Anything else is an error
// naming file:line.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Token {
  std::string text;
  int line = 0;
};

struct StructDef {
  std::string qualified;  // ptg::msg::Name
  std::string file;       // stem of the IDL file that declares it
  std::vector<std::string> fields;
  std::vector<std::string> field_types;  // first token of the type, e.g. "Header", "sequence"
  std::vector<std::string> max_sizes;    // bound of an outer sequence<T, N>, "0" if unbounded
};

struct EnumDef {
  std::string qualified;
  std::vector<std::string> enumerators;
};

struct Catalog {
  std::vector<StructDef> structs;
  std::vector<EnumDef> enums;
};

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<Token> tokenize(const std::string& text, const std::string& file) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  const auto n = text.size();
  bool at_line_start = true;
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      at_line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
      continue;
    }
    if (at_line_start && c == '#') {  // preprocessor line: include guards and includes
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    at_line_start = false;
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const auto end = text.find("*/", i + 2);
      if (end == std::string::npos) {
        throw ParseError(file + ":" + std::to_string(line) + ": unterminated /* comment");
      }
      for (auto k = i; k < end; ++k) line += text[k] == '\n' ? 1 : 0;
      i = end + 2;
      continue;
    }
    if (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_') {
      std::size_t j = i;
      while (j < n && (std::isalnum(static_cast<unsigned char>(text[j])) != 0 || text[j] == '_')) {
        ++j;
      }
      tokens.push_back({text.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (c == ':' && i + 1 < n && text[i + 1] == ':') {
      tokens.push_back({"::", line});
      i += 2;
      continue;
    }
    if (std::string("{};<>,[]").find(c) != std::string::npos) {
      tokens.push_back({std::string(1, c), line});
      ++i;
      continue;
    }
    if (c == '@') {
      throw ParseError(file + ":" + std::to_string(line) +
                       ": annotations are not supported by ptg_reflect_gen");
    }
    throw ParseError(file + ":" + std::to_string(line) + ": unexpected character '" +
                     std::string(1, c) + "'");
  }
  return tokens;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file, Catalog& out)
      : tokens_(std::move(tokens)), file_(std::move(file)), out_(out) {}

  void parse() {
    while (pos_ < tokens_.size()) {
      const auto& t = next();
      if (t.text == "module") {
        modules_.push_back(identifier());
        expect("{");
      } else if (t.text == "}") {
        if (modules_.empty()) fail(t, "'}' without an open module");
        modules_.pop_back();
        expect(";");
      } else if (t.text == "struct") {
        parse_struct();
      } else if (t.text == "enum") {
        parse_enum();
      } else {
        fail(t, "expected module, struct or enum, got '" + t.text + "'");
      }
    }
    if (!modules_.empty()) {
      throw ParseError(file_ + ": end of file inside module " + modules_.back());
    }
  }

 private:
  const Token& next() {
    if (pos_ >= tokens_.size()) throw ParseError(file_ + ": unexpected end of file");
    return tokens_[pos_++];
  }
  const Token& peek() const {
    if (pos_ >= tokens_.size()) throw ParseError(file_ + ": unexpected end of file");
    return tokens_[pos_];
  }
  [[noreturn]] void fail(const Token& t, const std::string& what) const {
    throw ParseError(file_ + ":" + std::to_string(t.line) + ": " + what);
  }
  void expect(const std::string& text) {
    const auto& t = next();
    if (t.text != text) fail(t, "expected '" + text + "', got '" + t.text + "'");
  }
  std::string identifier() {
    const auto& t = next();
    if (t.text.empty() ||
        (std::isalpha(static_cast<unsigned char>(t.text[0])) == 0 && t.text[0] != '_')) {
      fail(t, "expected a name, got '" + t.text + "'");
    }
    return t.text;
  }
  std::string qualify(const std::string& name) const {
    std::string q;
    for (const auto& m : modules_) q += m + "::";
    return q + name;
  }

  void parse_struct() {
    StructDef def;
    def.file = std::filesystem::path(file_).stem().string();
    def.qualified = qualify(identifier());
    expect("{");
    while (peek().text != "}") {
      // A field: type tokens, then the name, then optional [N] dimensions, then ';'.
      std::vector<Token> field;
      while (peek().text != ";") field.push_back(next());
      const Token semicolon = next();
      std::size_t name_at = field.size();
      while (name_at > 0 &&
             (field[name_at - 1].text == "]" || field[name_at - 1].text == "[" ||
              std::isdigit(static_cast<unsigned char>(field[name_at - 1].text[0])) != 0)) {
        --name_at;
      }
      if (name_at < 2) fail(semicolon, "expected 'type name;' in struct " + def.qualified);
      def.fields.push_back(field[name_at - 1].text);
      def.field_types.push_back(field.front().text);
      def.max_sizes.push_back(sequence_bound(field, name_at - 1));
    }
    expect("}");
    expect(";");
    if (def.fields.empty()) fail(tokens_[pos_ - 1], "empty struct " + def.qualified);
    out_.structs.push_back(std::move(def));
  }

  // For "sequence < T , N >": N; for an unbounded sequence or any other type: "0".
  static std::string sequence_bound(const std::vector<Token>& type, std::size_t end) {
    if (type.front().text != "sequence") return "0";
    int depth = 0;
    for (std::size_t i = 1; i < end; ++i) {
      const auto& t = type[i].text;
      if (t == "<") ++depth;
      if (t == ">") --depth;
      if (t == "," && depth == 1 && i + 1 < end) return type[i + 1].text;
    }
    return "0";
  }

  void parse_enum() {
    EnumDef def;
    def.qualified = qualify(identifier());
    expect("{");
    for (;;) {
      def.enumerators.push_back(identifier());
      const auto& t = next();
      if (t.text == "}") break;
      if (t.text != ",") fail(t, "expected ',' or '}' in enum " + def.qualified);
    }
    expect(";");
    out_.enums.push_back(std::move(def));
  }

  std::vector<Token> tokens_;
  std::string file_;
  Catalog& out_;
  std::vector<std::string> modules_;
  std::size_t pos_ = 0;
};

bool is_topic(const StructDef& s) {
  return !s.fields.empty() && s.fields.front() == "header" &&
         (s.field_types.front() == "MessageHeader" || s.field_types.front() == "PlainHeader");
}

std::string emit_reflect(const Catalog& cat, const std::vector<std::string>& headers) {
  std::ostringstream o;
  o << "// Generated by ptg_reflect_gen from the IDL catalog. Do not edit.\n#pragma once\n\n"
       "#include <array>\n#include <cstddef>\n#include <string_view>\n#include <tuple>\n"
       "#include <type_traits>\n#include <utility>\n\n";
  for (const auto& h : headers) o << "#include \"" << h << "\"\n";
  o << "\nnamespace ptg::msgs::reflect {\n\n"
       "// What a visitor learns of a field besides its value.\n"
       "struct Field {\n  std::string_view name;\n"
       "  std::size_t max_size;  // bound of a sequence<T, N>; 0: unbounded or not a "
       "sequence\n};\n\n"
       "// Primary template: T is not a catalog struct.\n"
       "template <class T>\nstruct StructInfo {\n  static constexpr bool kReflected = false;\n};\n"
       "template <class T>\nstruct EnumInfo {\n  static constexpr bool kReflected = false;\n};\n\n";
  for (const auto& s : cat.structs) {
    const std::string t = "::" + s.qualified;
    o << "template <>\nstruct StructInfo<" << t << "> {\n"
      << "  static constexpr bool kReflected = true;\n"
      << "  static constexpr std::string_view kName = \"" << s.qualified << "\";\n"
      << "  static constexpr bool kTopic = " << (is_topic(s) ? "true" : "false") << ";\n"
      << "  static constexpr std::array<std::string_view, " << s.fields.size() << "> kFields = {";
    for (std::size_t i = 0; i < s.fields.size(); ++i) {
      o << (i != 0 ? ", " : "") << '"' << s.fields[i] << '"';
    }
    o << "};\n  using FieldTypes = std::tuple<";
    for (std::size_t i = 0; i < s.fields.size(); ++i) {
      o << (i != 0 ? ",\n      " : "") << "std::remove_cvref_t<decltype(std::declval<const " << t
        << "&>()." << s.fields[i] << "())>";
    }
    o << ">;\n};\n";
    for (const char* constness : {"const ", ""}) {
      o << "template <class Visitor>\nvoid for_each_field(" << constness << t
        << "& m, Visitor&& v) {\n";
      for (std::size_t i = 0; i < s.fields.size(); ++i) {
        o << "  v(Field{\"" << s.fields[i] << "\", " << s.max_sizes[i] << "}, m." << s.fields[i]
          << "());\n";
      }
      o << "}\n";
    }
    o << "\n";
  }
  for (const auto& e : cat.enums) {
    const std::string t = "::" + e.qualified;
    o << "template <>\nstruct EnumInfo<" << t << "> {\n"
      << "  static constexpr bool kReflected = true;\n"
      << "  static constexpr std::string_view kName = \"" << e.qualified << "\";\n"
      << "  static constexpr std::array<std::string_view, " << e.enumerators.size()
      << "> kNames = {";
    for (std::size_t i = 0; i < e.enumerators.size(); ++i) {
      o << (i != 0 ? ", " : "") << '"' << e.enumerators[i] << '"';
    }
    o << "};\n};\n\n";
  }
  auto type_list = [&](const char* name, bool topics_only) {
    o << "using " << name << " = std::tuple<";
    bool first = true;
    for (const auto& s : cat.structs) {
      if (topics_only && !is_topic(s)) continue;
      o << (first ? "" : ",\n    ") << "::" << s.qualified;
      first = false;
    }
    o << ">;\n";
  };
  o << "// Every struct of the catalog, in declaration order.\n";
  type_list("AllStructs", false);
  o << "// The structs of each IDL file.\nnamespace by_file {\n";
  std::vector<std::string> files;
  for (const auto& s : cat.structs) {
    if (std::find(files.begin(), files.end(), s.file) == files.end()) files.push_back(s.file);
  }
  for (const auto& f : files) {
    o << "using " << f << " = std::tuple<";
    bool first = true;
    for (const auto& s : cat.structs) {
      if (s.file != f) continue;
      o << (first ? "" : ",\n    ") << "::" << s.qualified;
      first = false;
    }
    o << ">;\n";
  }
  o << "}  // namespace by_file\n";
  o << "// The structs that start with a header: the ones that travel on topics.\n";
  type_list("TopicTypes", true);
  o << "\n}  // namespace ptg::msgs::reflect\n";
  return o.str();
}

std::string emit_pubsub(const Catalog& cat, const std::vector<std::string>& headers) {
  std::ostringstream o;
  o << "// Generated by ptg_reflect_gen from the IDL catalog. Do not edit.\n#pragma once\n\n";
  for (const auto& h : headers) {
    o << "#include \"" << h.substr(0, h.size() - 2) << "PubSubTypes.h\"\n";
  }
  o << "\nnamespace ptg::msgs::reflect {\n\n"
       "// The fastddsgen TopicDataType of a catalog type.\n"
       "template <class T>\nstruct PubSubTypeOf;\n";
  for (const auto& s : cat.structs) {
    o << "template <>\nstruct PubSubTypeOf<::" << s.qualified
      << "> {\n  using type = ::" << s.qualified << "PubSubType;\n};\n";
  }
  o << "\n}  // namespace ptg::msgs::reflect\n";
  return o.str();
}

// Each struct's idlc topic descriptor by its DDS type name, for Cyclone-based tools.
std::string emit_cyclone_catalog(const Catalog& cat, const std::vector<std::string>& stems) {
  std::ostringstream o;
  o << "/* Generated by ptg_reflect_gen from the IDL catalog. Do not edit. */\n";
  for (const auto& stem : stems) o << "#include \"idl/cyclone/" << stem << ".h\"\n";
  o << "#include \"idl/msgs/cyclone_catalog.h\"\n\n"
       "const struct ptg_cyclone_type ptg_cyclone_catalog[] = {\n";
  for (const auto& s : cat.structs) {
    std::string symbol = s.qualified;
    for (std::size_t at = symbol.find("::"); at != std::string::npos; at = symbol.find("::")) {
      symbol.replace(at, 2, "_");
    }
    o << "    {\"" << s.qualified << "\", &" << symbol << "_desc},\n";
  }
  o << "};\nconst size_t ptg_cyclone_catalog_size = " << cat.structs.size() << ";\n";
  return o.str();
}

// Rewrites only on change, so that an unchanged catalog does not rebuild its users.
void write_if_changed(const std::filesystem::path& path, const std::string& text) {
  {
    std::ifstream old(path);
    std::stringstream prev;
    prev << old.rdbuf();
    if (old && prev.str() == text) return;
  }
  std::ofstream out(path);
  out << text;
  if (!out) throw ParseError(path.string() + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: ptg_reflect_gen OUT_DIR GENERATED_HEADER_PREFIX FILE.idl...\n";
    return 1;
  }
  try {
    Catalog cat;
    std::vector<std::string> headers;
    std::vector<std::string> stems;
    std::set<std::string> seen;
    for (int i = 3; i < argc; ++i) {
      const std::filesystem::path path(argv[i]);
      std::ifstream in(path);
      if (!in) throw ParseError(path.string() + ": cannot open");
      std::stringstream buf;
      buf << in.rdbuf();
      Parser(tokenize(buf.str(), path.string()), path.string(), cat).parse();
      headers.push_back(std::string(argv[2]) + path.stem().string() + ".h");
      stems.push_back(path.stem().string());
    }
    for (const auto& s : cat.structs) {
      if (!seen.insert(s.qualified).second)
        throw ParseError("struct defined twice: " + s.qualified);
    }
    const std::filesystem::path out_dir(argv[1]);
    std::filesystem::create_directories(out_dir);
    write_if_changed(out_dir / "reflect.hpp", emit_reflect(cat, headers));
    write_if_changed(out_dir / "pubsub_traits.hpp", emit_pubsub(cat, headers));
    write_if_changed(out_dir / "cyclone_catalog.c", emit_cyclone_catalog(cat, stems));
  } catch (const ParseError& e) {
    std::cerr << "ptg_reflect_gen: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
