#include "tools/cli/options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "tools/cli/text.hpp"

namespace ptg::cli {

namespace {

// Shortest text that reads back as the same double: "0.05", "1000", "2.5".
std::string number_text(double v) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc{} ? std::string(buffer, end) : std::to_string(v);
}

std::string value_text(const Value& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return number_text(*d);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return std::get<bool>(v) ? "set" : "unset";
}

std::string joined(const std::vector<std::string>& items, std::string_view separator,
                   std::string_view last_separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? last_separator : separator;
    out += items[i];
  }
  return out;
}

// The values an integer or number option accepts, after its value: "in 1..256", "in (0, 1000] s",
// ">= 0 s"; "" when it takes any. `unbreakable`: the range and unit never split across lines.
std::string range_phrase(const OptionSpec& o, bool unbreakable) {
  const std::string range = o.kind == ValueKind::kInteger  ? o.integers.text()
                            : o.kind == ValueKind::kNumber ? o.numbers.text()
                                                           : std::string();
  if (range.empty()) return "";
  const std::string bounds = range + (o.unit.empty() ? "" : " " + o.unit);
  const bool interval = range[0] != '<' && range[0] != '>';
  return (interval ? "in " : "") + (unbreakable ? unbroken(bounds) : bounds);
}

// "--name", "-o": an option; "-", "-1.5", "VALUE=FILE": an operand.
bool looks_like_option(std::string_view arg) {
  if (arg.size() < 2 || arg[0] != '-') return false;
  if (arg[1] == '-') return arg.size() > 2;
  return std::isalpha(static_cast<unsigned char>(arg[1])) != 0;
}

// Insertions, deletions, substitutions and swaps of two neighbours ("--wiat" for "--wait")
// that turn `a` into `b`.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t columns = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * columns);
  const auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * columns + j]; };
  for (std::size_t i = 0; i <= a.size(); ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= b.size(); ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = at(i - 1, j - 1) + (a[i - 1] == b[j - 1] ? 0 : 1);
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
      }
    }
  }
  return at(a.size(), b.size());
}

}  // namespace

std::string IntegerRange::text() const {
  constexpr auto kLowest = std::numeric_limits<std::int64_t>::min();
  constexpr auto kHighest = std::numeric_limits<std::int64_t>::max();
  if (min == kLowest && max == kHighest) return "";
  if (min == kLowest) return "<= " + std::to_string(max);
  if (max == kHighest) return ">= " + std::to_string(min);
  return std::to_string(min) + ".." + std::to_string(max);
}

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min && (min_included ? v < *min : v <= *min)) return false;
  if (max && (max_included ? v > *max : v >= *max)) return false;
  return true;
}

std::string NumberRange::text() const {
  if (min && max) {
    return std::string(min_included ? "[" : "(") + number_text(*min) + ", " + number_text(*max) +
           (max_included ? "]" : ")");
  }
  if (min) return std::string(min_included ? ">= " : "> ") + number_text(*min);
  if (max) return std::string(max_included ? "<= " : "< ") + number_text(*max);
  return "";
}

std::string OptionSpec::expected() const {
  const std::string range = range_phrase(*this, /*unbreakable=*/false);
  switch (kind) {
    case ValueKind::kFlag:
      return "no value";
    case ValueKind::kInteger:
      return "an integer" + (range.empty() ? "" : " " + range);
    case ValueKind::kNumber:
      return "a number" + (range.empty() ? "" : " " + range);
    case ValueKind::kChoice:
      return joined(choices, ", ", " or ");
    case ValueKind::kText:
    case ValueKind::kPath:
      break;
  }
  return "a non-empty " + value_name;
}

std::string OptionSpec::usage() const {
  std::vector<std::string> names{name};
  names.insert(names.end(), aliases.begin(), aliases.end());
  // Short spellings first, as manuals list them: "-h, --help".
  std::stable_sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    return !a.starts_with("--") && b.starts_with("--");
  });
  return joined(names, ", ", ", ") + (value_name.empty() ? "" : " " + value_name);
}

template <class T>
OptionSpec& OptionBuilder<T>::spec() const {
  return table_.options_.at(index_);
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::help(std::string text) {
  spec().help = std::move(text);
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::default_value(const T& value) {
  if constexpr (std::is_same_v<T, std::filesystem::path>) {
    spec().default_value = value.string();
  } else {
    spec().default_value = value;
  }
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::default_text(std::string text) {
  spec().default_text = std::move(text);
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::repeatable() {
  spec().repeatable = true;
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::required() {
  spec().required = true;
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::alias(std::string name) {
  if (table_.find(name)) throw std::logic_error("option " + name + " declared twice");
  spec().aliases.push_back(std::move(name));
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::value_name(std::string name) {
  spec().value_name = std::move(name);
  return *this;
}

template <class T>
OptionBuilder<T>& OptionBuilder<T>::not_in_synopsis() {
  spec().in_synopsis = false;
  return *this;
}

template <class T>
OptionBuilder<T>::operator OptionKey<T>() const {
  return OptionKey<T>(index_);
}

template class OptionBuilder<bool>;
template class OptionBuilder<std::int64_t>;
template class OptionBuilder<double>;
template class OptionBuilder<std::string>;
template class OptionBuilder<std::filesystem::path>;

OptionTable::OptionTable(CommandInfo info) : info_(std::move(info)) {
  flag("--help").alias("-h").help("print this page and exit").not_in_synopsis();
}

template <class T>
OptionBuilder<T> OptionTable::declare(OptionSpec spec) {
  // Two options of one name would make the second unreachable: a mistake in the table itself.
  if (find(spec.name)) throw std::logic_error("option " + spec.name + " declared twice");
  options_.push_back(std::move(spec));
  return OptionBuilder<T>(*this, options_.size() - 1);
}

OptionBuilder<bool> OptionTable::flag(std::string name) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.kind = ValueKind::kFlag;
  return declare<bool>(std::move(spec));
}

OptionBuilder<std::int64_t> OptionTable::integer(std::string name, std::string value_name,
                                                 IntegerRange range, std::string unit) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.kind = ValueKind::kInteger;
  spec.value_name = std::move(value_name);
  spec.integers = range;
  spec.unit = std::move(unit);
  return declare<std::int64_t>(std::move(spec));
}

OptionBuilder<double> OptionTable::number(std::string name, std::string value_name,
                                          NumberRange range, std::string unit) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.kind = ValueKind::kNumber;
  spec.value_name = std::move(value_name);
  spec.numbers = range;
  spec.unit = std::move(unit);
  return declare<double>(std::move(spec));
}

OptionBuilder<std::string> OptionTable::text(std::string name, std::string value_name) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.kind = ValueKind::kText;
  spec.value_name = std::move(value_name);
  return declare<std::string>(std::move(spec));
}

OptionBuilder<std::string> OptionTable::choice(std::string name, std::vector<std::string> choices) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.kind = ValueKind::kChoice;
  spec.value_name = joined(choices, "|", "|");
  spec.choices = std::move(choices);
  return declare<std::string>(std::move(spec));
}

OptionBuilder<std::filesystem::path> OptionTable::path(std::string name, std::string value_name) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.kind = ValueKind::kPath;
  spec.value_name = std::move(value_name);
  return declare<std::filesystem::path>(std::move(spec));
}

std::optional<std::size_t> OptionTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < options_.size(); ++i) {
    const auto& o = options_[i];
    if (o.name == name || std::find(o.aliases.begin(), o.aliases.end(), name) != o.aliases.end()) {
      return i;
    }
  }
  return std::nullopt;
}

std::vector<OptionSpec> OptionTable::options() const {
  std::vector<OptionSpec> out(options_.begin() + 1, options_.end());
  out.push_back(options_.front());
  return out;
}

std::string OptionTable::error_prefix() const {
  return info_.command.empty() ? "" : info_.command + ": ";
}

ParsedArgs OptionTable::parse(std::span<const std::string> args) const {
  const std::vector<std::string_view> views(args.begin(), args.end());
  return parse(std::span<const std::string_view>(views));
}

ParsedArgs OptionTable::parse(std::span<const std::string_view> args) const {
  ParsedArgs parsed;
  parsed.given_.resize(options_.size());
  for (const auto& o : options_) parsed.defaults_.push_back(o.default_value);
  const std::string prefix = error_prefix();
  bool options_ended = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (!options_ended && arg == "--") {
      options_ended = true;
      continue;
    }
    if (options_ended || !looks_like_option(arg)) {
      parsed.operands_.emplace_back(arg);
      continue;
    }
    const auto index = find(arg);
    if (!index) {
      std::vector<std::string> names;
      for (const auto& o : options_) {
        names.push_back(o.name);
        names.insert(names.end(), o.aliases.begin(), o.aliases.end());
      }
      const std::string near = closest_name(arg, names);
      throw UsageError(prefix + "unknown option '" + std::string(arg) + "'" +
                       (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    if (*index == 0) {
      parsed.help_requested_ = true;
      return parsed;
    }
    const OptionSpec& o = options_[*index];
    auto& values = parsed.given_[*index];
    if (o.kind == ValueKind::kFlag) {
      values.emplace_back(true);
      continue;
    }
    if (i + 1 >= args.size()) {
      throw UsageError(prefix + std::string(arg) + " needs a value: " + o.expected());
    }
    const std::string_view text = args[++i];
    const auto malformed = [&] {
      return UsageError(prefix + std::string(arg) + ": expected " + o.expected() + ", got '" +
                        std::string(text) + "'");
    };
    switch (o.kind) {
      case ValueKind::kInteger: {
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc{} || end != text.data() + text.size() || !o.integers.contains(v)) {
          throw malformed();
        }
        values.emplace_back(v);
        break;
      }
      case ValueKind::kNumber: {
        double v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc{} || end != text.data() + text.size() || !o.numbers.contains(v)) {
          throw malformed();
        }
        values.emplace_back(v);
        break;
      }
      case ValueKind::kChoice:
        if (std::find(o.choices.begin(), o.choices.end(), text) == o.choices.end()) {
          throw malformed();
        }
        values.emplace_back(std::string(text));
        break;
      case ValueKind::kText:
      case ValueKind::kPath:
        if (text.empty()) throw malformed();
        values.emplace_back(std::string(text));
        break;
      case ValueKind::kFlag:
        break;
    }
  }
  for (std::size_t i = 0; i < options_.size(); ++i) {
    if (options_[i].required && parsed.given_[i].empty()) {
      throw UsageError(prefix + options_[i].name + " " + options_[i].value_name + " is required");
    }
  }
  return parsed;
}

std::string OptionTable::synopsis(int indent, int width) const {
  std::string head = info_.program;
  if (!info_.command.empty()) head += " " + info_.command;
  std::vector<std::string> words;
  if (!info_.operands.empty()) words.push_back(info_.operands);
  const auto word = [](const OptionSpec& o) {
    return o.name + (o.value_name.empty() ? "" : " " + o.value_name);
  };
  for (const auto& o : options_) {
    if (o.in_synopsis && o.required) words.push_back(word(o) + (o.repeatable ? "..." : ""));
  }
  for (const auto& o : options_) {
    if (o.in_synopsis && !o.required) {
      words.push_back("[" + word(o) + "]" + (o.repeatable ? "..." : ""));
    }
  }
  return wrap_words(words, std::string(static_cast<std::size_t>(indent), ' ') + head,
                    indent + static_cast<int>(head.size()) + 1, width);
}

std::string OptionTable::options_text(int indent, int width, bool with_help) const {
  // Names up to this long share their first line with the help; longer ones stand alone.
  constexpr std::size_t kNameColumn = 20;
  auto listed = options();
  if (!with_help) listed.pop_back();
  std::size_t longest = 0;
  for (const auto& o : listed) longest = std::max(longest, std::min(o.usage().size(), kNameColumn));
  const int column = indent + static_cast<int>(longest) + 2;
  std::string out;
  for (const auto& o : listed) {
    std::vector<std::string> facts;
    // A range, and a value with its unit, stay on one line: "(0, 1000] s", "0.5 s".
    if (const auto range = range_phrase(o, /*unbreakable=*/true); !range.empty()) {
      facts.push_back(o.value_name + " " + range);
    }
    if (!o.default_text.empty()) {
      facts.push_back("default " + o.default_text);
    } else if (o.default_value) {
      facts.push_back("default " + unbroken(value_text(*o.default_value) +
                                            (o.unit.empty() ? "" : " " + o.unit)));
    }
    if (o.required) facts.emplace_back("required");
    if (o.repeatable) facts.emplace_back("repeatable");
    std::string help = o.help;
    if (!facts.empty()) help += (help.empty() ? "" : "; ") + joined(facts, ", ", ", ");
    std::string head = std::string(static_cast<std::size_t>(indent), ' ') + o.usage();
    if (static_cast<int>(head.size()) + 2 > column) {
      out += head + "\n";
      head.clear();
    }
    head.resize(static_cast<std::size_t>(column), ' ');
    out += wrap_words(split_words(help), head, column, width);
  }
  return out;
}

std::string closest_name(std::string_view name, std::span<const std::string> candidates) {
  // Without its dashes a name must keep more than it loses: "-x" is no typo of "-h".
  const std::size_t letters = name.size() - std::min(name.find_first_not_of('-'), name.size());
  if (letters < 2) return "";
  const std::size_t allowed = std::min(std::max<std::size_t>(1, letters / 3), letters - 1);
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace ptg::cli
