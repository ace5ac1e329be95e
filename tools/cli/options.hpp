// One command's options, each declared once: the table parses and checks a command line and
// writes the command's SYNOPSIS line and OPTIONS list, so that what a command accepts and what
// its manual says come from the same declaration.
//
//   cli::OptionTable table({.program = "ptgraph", .command = "run", ...});
//   const cli::IntegerOption threads =
//       table.integer("--threads", "N", {1, 256}).help("worker threads");
//   const cli::ParsedArgs args = table.parse(rest);  // throws cli::UsageError
//   if (args.has(threads)) pool_size = args.value(threads);
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace ptg::cli {

// A command line the table refuses. what() names the command, the option and what it expects:
// "run: --threads: expected an integer in 1..256, got '2.5'".
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ValueKind { kFlag, kInteger, kNumber, kText, kChoice, kPath };

// The integers an option accepts, both ends included.
struct IntegerRange {
  std::int64_t min = std::numeric_limits<std::int64_t>::min();
  std::int64_t max = std::numeric_limits<std::int64_t>::max();

  bool contains(std::int64_t v) const { return v >= min && v <= max; }
  // "1..256", ">= 0", "<= 9", or "" for every int64.
  std::string text() const;
};

// The finite numbers an option accepts: each end open, closed or absent.
struct NumberRange {
  std::optional<double> min;
  bool min_included = true;
  std::optional<double> max;
  bool max_included = true;

  static NumberRange any() { return {}; }
  static NumberRange at_least(double min) { return {min, true, std::nullopt, true}; }
  static NumberRange above(double min) { return {min, false, std::nullopt, true}; }
  static NumberRange closed(double min, double max) { return {min, true, max, true}; }
  static NumberRange above_up_to(double min, double max) { return {min, false, max, true}; }

  bool contains(double v) const;
  // "[0, 1]", "(0, 1000]", "> 0", ">= 0", or "" for any number.
  std::string text() const;
};

// A value as the table stores it; a path is kept as its text.
using Value = std::variant<bool, std::int64_t, double, std::string>;

// One declared option, as the parser and the manual see it.
struct OptionSpec {
  std::string name;                  // "--threads", or a short "-o"
  std::vector<std::string> aliases;  // other spellings: "-h" for "--help"
  ValueKind kind = ValueKind::kFlag;
  std::string value_name;  // "N", "FILE", "wall|sim"; empty for a flag
  IntegerRange integers;
  NumberRange numbers;
  std::vector<std::string> choices;
  std::string unit;  // "s", "m", "ms": after the range and the default in the manual
  std::optional<Value> default_value;
  std::string default_text;  // what the manual says the default is; from default_value if empty
  std::string help;          // one sentence, wrapped to the page
  bool repeatable = false;   // every occurrence kept, in order; otherwise the last one wins
  bool required = false;     // parse() refuses a command line without it
  bool in_synopsis = true;   // false: the operands text of the command already shows it

  // "an integer in 1..256", "a number in (0, 1000] s", "wall or sim", "a non-empty FILE".
  std::string expected() const;
  // "--threads N", "-h, --help".
  std::string usage() const;
};

// The key to one option's value in ParsedArgs; T is what the value is read as.
template <class T>
class OptionKey {
 public:
  std::size_t index() const { return index_; }

 private:
  friend class OptionTable;
  template <class U>
  friend class OptionBuilder;
  explicit OptionKey(std::size_t index) : index_(index) {}
  std::size_t index_;
};

using FlagOption = OptionKey<bool>;
using IntegerOption = OptionKey<std::int64_t>;
using NumberOption = OptionKey<double>;
using TextOption = OptionKey<std::string>;  // text and choices
using PathOption = OptionKey<std::filesystem::path>;

class OptionTable;

// Sets an option's properties right after its declaration; converts to its key.
template <class T>
class OptionBuilder {
 public:
  OptionBuilder(OptionTable& table, std::size_t index) : table_(table), index_(index) {}

  OptionBuilder& help(std::string text);
  // The value when the option is not given; the manual says "default VALUE UNIT".
  OptionBuilder& default_value(const T& value);
  // The manual's words for a default that is no value of the option ("one per core").
  OptionBuilder& default_text(std::string text);
  OptionBuilder& repeatable();
  OptionBuilder& required();
  OptionBuilder& alias(std::string name);
  // The placeholder for the value in the synopsis and the OPTIONS list, instead of the one
  // given at declaration (a choice's "depth|rgb|..." becomes "W").
  OptionBuilder& value_name(std::string name);
  OptionBuilder& not_in_synopsis();

  operator OptionKey<T>() const;  // NOLINT(google-explicit-constructor): the declaration's result

 private:
  OptionSpec& spec() const;
  OptionTable& table_;
  std::size_t index_;
};

// Where a table belongs: its errors start with `command`, its synopsis with program and command.
struct CommandInfo {
  std::string program;      // "ptgraph"
  std::string command;      // "run"; empty for a program without commands (ptfloor)
  std::string operands;     // "FILE (--host NAME | --local)": the synopsis before the options
  std::string summary;      // the NAME line of the command's page: "run a graph's hosts"
  std::string description;  // the command's prose, unindented, as it is printed
};

class ParsedArgs;

class OptionTable {
 public:
  // Every table has --help (-h): parse() stops there and ParsedArgs::help_requested() says so.
  explicit OptionTable(CommandInfo info);

  OptionBuilder<bool> flag(std::string name);
  OptionBuilder<std::int64_t> integer(std::string name, std::string value_name, IntegerRange range,
                                      std::string unit = {});
  OptionBuilder<double> number(std::string name, std::string value_name, NumberRange range,
                               std::string unit = {});
  OptionBuilder<std::string> text(std::string name, std::string value_name);
  OptionBuilder<std::string> choice(std::string name, std::vector<std::string> choices);
  OptionBuilder<std::filesystem::path> path(std::string name, std::string value_name);

  // The command line after the command's name. An argument starting with "--", or "-" and a
  // letter, is an option; one that takes a value takes the next argument whatever it is. "--"
  // ends the options. Everything else is an operand. Throws UsageError: an unknown option (with
  // the closest known name), a missing or malformed value, a value out of range, a required
  // option missing.
  ParsedArgs parse(std::span<const std::string_view> args) const;
  ParsedArgs parse(std::span<const std::string> args) const;

  const CommandInfo& info() const { return info_; }
  // In declaration order, --help last.
  std::vector<OptionSpec> options() const;
  // "run: " or "" for a program without commands.
  std::string error_prefix() const;

  // "ptgraph run FILE (--host NAME | --local) [--duration S] [--interface ADDR]...", wrapped to
  // `width` columns under `indent` spaces, continuation lines aligned after the command.
  std::string synopsis(int indent, int width) const;
  // One entry per option (--help last, unless `with_help` is false): "--threads N", then the
  // help, the range, the default, whether it is required or repeatable, wrapped to `width`
  // under `indent` spaces. Empty when there is no option to list.
  std::string options_text(int indent, int width, bool with_help = true) const;

 private:
  template <class T>
  friend class OptionBuilder;
  template <class T>
  OptionBuilder<T> declare(OptionSpec spec);
  std::optional<std::size_t> find(std::string_view name) const;

  CommandInfo info_;
  std::vector<OptionSpec> options_;  // [0] is --help
};

// What parse() found: the operands, and the values of each option by its key.
class ParsedArgs {
 public:
  const std::vector<std::string>& operands() const { return operands_; }
  bool help_requested() const { return help_requested_; }

  // Given on the command line (a flag: set).
  template <class T>
  bool has(OptionKey<T> key) const {
    return !given_.at(key.index()).empty();
  }
  // The last value given, else the default, else nothing.
  template <class T>
  std::optional<T> get(OptionKey<T> key) const {
    const auto& values = given_.at(key.index());
    if (!values.empty()) return read<T>(values.back());
    if (const auto& d = defaults_.at(key.index())) return read<T>(*d);
    return std::nullopt;
  }
  // get() of an option that is given or has a default; std::logic_error otherwise.
  template <class T>
  T value(OptionKey<T> key) const {
    auto v = get(key);
    if (!v) throw std::logic_error("option #" + std::to_string(key.index()) + " has no value");
    return *v;
  }
  bool value(FlagOption key) const { return has(key); }
  // Every value given, in order (a repeatable option); empty when none was given.
  template <class T>
  std::vector<T> all(OptionKey<T> key) const {
    std::vector<T> out;
    for (const auto& v : given_.at(key.index())) out.push_back(read<T>(v));
    return out;
  }

 private:
  friend class OptionTable;
  template <class T>
  static T read(const Value& v) {
    if constexpr (std::is_same_v<T, std::filesystem::path>) {
      return std::filesystem::path(std::get<std::string>(v));
    } else {
      return std::get<T>(v);
    }
  }

  std::vector<std::string> operands_;
  std::vector<std::vector<Value>> given_;
  std::vector<std::optional<Value>> defaults_;
  bool help_requested_ = false;
};

// The name in `candidates` nearest to `name` by edit distance, when near enough to be a typo:
// at most a third of its letters (dashes aside) apart, at least 1, and fewer than it has; ""
// otherwise.
std::string closest_name(std::string_view name, std::span<const std::string> candidates);

}  // namespace ptg::cli
