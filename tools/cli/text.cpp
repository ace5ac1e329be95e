#include "tools/cli/text.hpp"

namespace ptg::cli {

namespace {

// What a word takes on the page: a kNoBreakSpace (two bytes) is one column.
std::size_t columns(std::string_view word) {
  std::size_t n = word.size();
  for (auto at = word.find(kNoBreakSpace); at != std::string_view::npos;
       at = word.find(kNoBreakSpace, at + kNoBreakSpace.size())) {
    n -= kNoBreakSpace.size() - 1;
  }
  return n;
}

std::string printed(std::string_view word) {
  std::string out;
  for (auto at = word.find(kNoBreakSpace); at != std::string_view::npos;
       at = word.find(kNoBreakSpace)) {
    out += word.substr(0, at);
    out += ' ';
    word.remove_prefix(at + kNoBreakSpace.size());
  }
  return out += word;
}

}  // namespace

std::string unbroken(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == ' ') {
      out += kNoBreakSpace;
    } else {
      out += c;
    }
  }
  return out;
}

std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : text) {
    if (c == ' ' || c == '\n') {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

std::string wrap_words(const std::vector<std::string>& words, const std::string& first, int indent,
                       int width) {
  std::string out;
  std::string line = first;
  std::size_t line_columns = first.size();
  bool has_word = false;
  for (const auto& w : words) {
    const std::size_t w_columns = columns(w);
    if (!has_word) {
      // A head that ends in a word ("ptgraph run") is followed by a space; a padded one is not.
      if (!line.empty() && line.back() != ' ') {
        line += ' ';
        ++line_columns;
      }
      has_word = true;
    } else if (line_columns + 1 + w_columns > static_cast<std::size_t>(width)) {
      out += line + "\n";
      line.assign(static_cast<std::size_t>(indent), ' ');
      line_columns = static_cast<std::size_t>(indent);
    } else {
      line += ' ';
      ++line_columns;
    }
    line += printed(w);
    line_columns += w_columns;
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return out + line + "\n";
}

std::string indented(std::string_view text, int spaces) {
  std::string out;
  const std::string pad(static_cast<std::size_t>(spaces), ' ');
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const auto line = text.substr(start, end - start);
    if (!line.empty()) out += pad;
    out += line;
    out += '\n';
    start = end + 1;
  }
  return out;
}

}  // namespace ptg::cli
