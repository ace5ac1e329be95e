// What the spy's reports share: number formatting, an aligned text table, one JSON object a
// line, and how a participant is named (its host, process, machine). Internal to graph/spy.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "graph/model/json.hpp"
#include "graph/spy/reports.hpp"

namespace ptg::spy::detail {

namespace json = graph::json;

class Table {
 public:
  explicit Table(std::vector<std::string> headers) : rows_{std::move(headers)} {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string format() const {
    std::vector<std::size_t> width;
    for (const auto& r : rows_) {
      if (width.size() < r.size()) width.resize(r.size(), 0);
      for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
    }
    std::string out;
    for (const auto& r : rows_) {
      std::string line;
      for (std::size_t i = 0; i < r.size(); ++i) {
        line += r[i];
        if (i + 1 < r.size()) line.append(width[i] - r[i].size() + 2, ' ');
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
    return out;
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

// One JSON object built field by field.
class JsonLine {
 public:
  JsonLine& text(const std::string& key, const std::string& v) { return raw(key, json::quote(v)); }
  JsonLine& number(const std::string& key, double v) {
    return raw(key, std::isfinite(v) ? json::number(v) : "null");
  }
  JsonLine& maybe(const std::string& key, const std::optional<double>& v) {
    return v ? number(key, *v) : raw(key, "null");
  }
  JsonLine& integer(const std::string& key, std::int64_t v) { return raw(key, std::to_string(v)); }
  JsonLine& flag(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonLine& raw(const std::string& key, const std::string& v) {
    out_ += (out_.empty() ? "{" : ", ") + json::quote(key) + ": " + v;
    return *this;
  }
  std::string line() const { return (out_.empty() ? "{" : out_) + "}\n"; }

 private:
  std::string out_;
};

// "ptg/GRAPH/TOPIC" or "ptg/GRAPH/HOST/TOPIC" -> graph and topic, else nullopt.
struct GraphTopic {
  std::string graph;
  std::string topic;
};
std::optional<GraphTopic> split_dds_topic(const std::string& dds,
                                          const std::vector<std::string>& hosts);

std::string fixed(double v, int digits);

std::string short_type(const std::string& type);

bool is_runtime_topic(const std::string& dds);

std::string machine_of(const ParticipantInfo& p, const HostRecord* rec);

// The operating system's host name part of "name (addresses)".
std::string machine_name(const std::string& machine);

std::vector<std::string> hosts_known(const SpyContext& c);

// The dotted IPv4 addresses in a text ("10.0.0.2, 10.0.1.2", "udp/10.0.0.2:7410@3").
std::set<std::string> ipv4_addresses(const std::string& text);

std::string host_label(const SpyContext& c, const ParticipantInfo* p);

std::string process_label(const ParticipantInfo* p);

std::string component_of(const SpyContext& c, const ParticipantInfo* p, const std::string& dds,
                         bool writer);

std::string most_common(const std::vector<std::string>& values);

double mbps(double bytes_per_s);

}  // namespace ptg::spy::detail
