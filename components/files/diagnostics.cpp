#include "components/files/diagnostics.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>
#include <tuple>

namespace ptg::files {

void Diagnostics::error(SourceLocation where, std::string key, std::string message,
                        std::string hint) {
  all_.push_back(
      {Severity::kError, std::move(where), std::move(key), std::move(message), std::move(hint)});
  ++errors_;
}

void Diagnostics::warning(SourceLocation where, std::string key, std::string message,
                          std::string hint) {
  all_.push_back(
      {Severity::kWarning, std::move(where), std::move(key), std::move(message), std::move(hint)});
}

std::string format(const Diagnostic& d) {
  std::string out = d.where.file;
  if (d.where.line > 0)
    out += ":" + std::to_string(d.where.line) + ":" + std::to_string(d.where.column);
  out += d.severity == Severity::kError ? ": error: " : ": warning: ";
  if (!d.key.empty()) out += d.key + ": ";
  out += d.message;
  if (!d.hint.empty()) out += "\n  hint: " + d.hint;
  return out;
}

std::string Diagnostics::format() const {
  std::vector<const Diagnostic*> sorted;
  sorted.reserve(all_.size());
  for (const auto& d : all_) sorted.push_back(&d);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic* a, const Diagnostic* b) {
    return std::tie(a->where.file, a->where.line, a->where.column) <
           std::tie(b->where.file, b->where.line, b->where.column);
  });
  std::string out;
  for (const auto* d : sorted) out += files::format(*d) + "\n";
  return out;
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const auto d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string suggestion(std::string_view word, const std::vector<std::string>& candidates) {
  if (auto c = closest(word, candidates); !c.empty()) return "did you mean '" + c + "'?";
  if (candidates.empty() || candidates.size() > 12) return "";
  std::string list;
  for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + c;
  return "expected one of: " + list;
}

std::optional<std::string> read_config_file(const std::filesystem::path& file,
                                            std::uintmax_t max_bytes, std::string_view what,
                                            Diagnostics& diagnostics) {
  std::error_code ec;
  const std::string name(what);
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) {
    diagnostics.error({file.string(), 0, 0}, "", name + " does not exist");
    return std::nullopt;
  }
  if (std::filesystem::is_directory(status)) {
    diagnostics.error({file.string(), 0, 0}, "", "a directory, expected a " + name);
    return std::nullopt;
  }
  // Never trust the size the file system reports: /dev/zero, a pipe or a file that grows while
  // it is read have no size or the wrong one. Read at most one byte past the limit.
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    diagnostics.error({file.string(), 0, 0}, "", "cannot open the " + name + " for reading");
    return std::nullopt;
  }
  std::string text;
  std::array<char, 1 << 16> chunk{};
  while (in && text.size() <= max_bytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(
                              std::min<std::uintmax_t>(chunk.size(), max_bytes + 1 - text.size())));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (text.size() > max_bytes) {
    diagnostics.error({file.string(), 0, 0}, "",
                      name + " is longer than " + size_text(max_bytes) +
                          ": stopped reading there; is this the right file?");
    return std::nullopt;
  }
  if (in.bad()) {
    diagnostics.error({file.string(), 0, 0}, "", "cannot read the " + name);
    return std::nullopt;
  }
  return text;
}

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (1U << 20U) && bytes % (1U << 20U) == 0)
    return std::to_string(bytes >> 20U) + " MiB";
  if (bytes >= (1U << 10U) && bytes % (1U << 10U) == 0)
    return std::to_string(bytes >> 10U) + " KiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace ptg::files
