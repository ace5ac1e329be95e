#include "tools/pteval/common.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace ptg::pteval {

int usage(const std::string& message) {
  std::cerr << "pteval: " << message << "\nTry 'pteval --help'.\n";
  return kUsage;
}

double parse_number(const std::string& text, const std::string& what) {
  double out = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(out)) {
    throw std::invalid_argument(what + " '" + text + "': expected a number");
  }
  return out;
}

Args parse(const std::vector<std::string>& args, std::size_t from,
           const std::set<std::string>& known) {
  Args a;
  for (std::size_t i = from; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (s.rfind("--", 0) == 0 || s == "-o") {
      const std::string name = s == "-o" ? "o" : s.substr(2);
      if (known.count(name) == 0) throw std::invalid_argument("unknown option '" + s + "'");
      if (i + 1 >= args.size()) throw std::invalid_argument(s + " needs a value");
      a.options.emplace(name, args[++i]);
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (out) return true;
  std::cerr << "pteval: cannot write " << path << "\n";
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
