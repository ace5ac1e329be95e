// Word wrapping for the manual pages the option tables write.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ptg::cli {

// The width of every manual page: lines are at most this many characters.
inline constexpr int kPageWidth = 96;

// A space that wrap_words never breaks a line at, printed as a space: "(0,\u00a01000]".
inline constexpr std::string_view kNoBreakSpace = "\u00a0";

// `text` with each space a kNoBreakSpace: a range or a value with its unit stays on one line.
std::string unbroken(std::string_view text);

// The words of `text`, split at spaces and newlines (not at kNoBreakSpace).
std::vector<std::string> split_words(std::string_view text);

// `words` after `first` (which holds the first line's start), separated by one space, on lines
// of at most `width` characters; continuation lines start with `indent` spaces. A word longer
// than a line gets a line of its own. Ends with a newline; kNoBreakSpace is printed as a space.
std::string wrap_words(const std::vector<std::string>& words, const std::string& first, int indent,
                       int width);

// Every non-empty line of `text` after `spaces` spaces.
std::string indented(std::string_view text, int spaces);

}  // namespace ptg::cli
