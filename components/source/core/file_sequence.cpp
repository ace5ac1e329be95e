#include "components/source/core/file_sequence.hpp"

#include <algorithm>
#include <cctype>
#include <ctime>
#include <regex>
#include <stdexcept>

namespace ptg::source {

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& e : v) out += (out.empty() ? "" : ", ") + e;
  return out;
}
}  // namespace

std::optional<std::int64_t> stamp_from_name(const std::string& file_name) {
  static const std::regex pattern(R"((\d{4})(\d{2})(\d{2})T(\d{2})(\d{2})(\d{2})(\.\d+)?)");
  std::smatch m;
  if (!std::regex_search(file_name, m, pattern)) return std::nullopt;
  std::tm t{};
  t.tm_year = std::stoi(m[1]) - 1900;
  t.tm_mon = std::stoi(m[2]) - 1;
  t.tm_mday = std::stoi(m[3]);
  t.tm_hour = std::stoi(m[4]);
  t.tm_min = std::stoi(m[5]);
  t.tm_sec = std::stoi(m[6]);
  if (t.tm_mon > 11 || t.tm_mday < 1 || t.tm_mday > 31 || t.tm_hour > 23 || t.tm_min > 59 ||
      t.tm_sec > 60) {
    return std::nullopt;
  }
  constexpr std::int64_t kNsPerS = 1'000'000'000;
  std::int64_t fraction_ns = 0;
  if (m[7].matched) {
    // ".ffffff": digits after the point, nanoseconds from the first nine
    std::int64_t scale = kNsPerS;
    for (const char digit : m[7].str().substr(1)) {
      scale /= 10;
      fraction_ns += (digit - '0') * scale;
    }
  }
  return static_cast<std::int64_t>(timegm(&t)) * kNsPerS + fraction_ns;
}

std::vector<SequenceFile> list_sequence(const std::filesystem::path& path,
                                        const std::vector<std::string>& extensions) {
  std::error_code ec;
  const auto matches = [&](const std::filesystem::path& p) {
    return std::find(extensions.begin(), extensions.end(), lower(p.extension().string())) !=
           extensions.end();
  };
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
      if (entry.is_regular_file(ec) && matches(entry.path())) files.push_back(entry.path());
    }
    if (files.empty()) {
      throw std::runtime_error(path.string() + ": no " + joined(extensions) +
                               " file in this folder");
    }
    std::sort(files.begin(), files.end());
  } else if (std::filesystem::is_regular_file(path, ec)) {
    if (!matches(path)) {
      throw std::runtime_error(path.string() + ": expected a " + joined(extensions) +
                               " file or a folder of them");
    }
    files.push_back(path);
  } else {
    throw std::runtime_error(path.string() + ": no such file or folder");
  }
  std::vector<SequenceFile> out;
  std::optional<std::int64_t> first;
  bool all_stamped = true;
  for (const auto& f : files) {
    const auto stamp = stamp_from_name(f.filename().string());
    all_stamped = all_stamped && stamp.has_value();
    if (stamp && !first) first = stamp;
    out.push_back({f, stamp});
  }
  for (auto& f : out) {
    // Times only when every file has one and they never go back: else play at the given rate.
    f.taken_ns = all_stamped ? std::optional<std::int64_t>(*f.taken_ns - *first) : std::nullopt;
  }
  for (std::size_t i = 1; i < out.size() && all_stamped; ++i) {
    if (*out[i].taken_ns < *out[i - 1].taken_ns) {
      for (auto& f : out) f.taken_ns.reset();
      break;
    }
  }
  return out;
}

}  // namespace ptg::source
