#include "tools/pteval/common.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace ptg::pteval {

int usage(const std::string& command, const std::string& what) {
  std::cerr << "pteval: " << (command.empty() ? "" : command + ": ") << what << "\nTry 'pteval "
            << (command.empty() ? "" : command + " ") << "--help'.\n";
  return exit_status::kUsage;
}

double parse_number(const std::string& text, const std::string& what) {
  double out = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(out)) {
    throw std::invalid_argument(what + " '" + text + "': expected a number");
  }
  return out;
}

bool write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (out) return true;
  std::cerr << "pteval: cannot write " << path.string() << "\n";
  return false;
}

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  std::ostringstream o;
  o.precision(digits);
  o << std::fixed << value;
  return o.str();
}

std::string number_text(double value) {
  std::ostringstream o;
  o << value;
  return o.str();
}

}  // namespace ptg::pteval
