// pteval's shared pieces: exit statuses, command-line options, reading a recording, and the
// commands (one file each: tracks.cpp, poses.cpp, tof.cpp; main.cpp dispatches).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "components/record/core/mcap.hpp"
#include "idl/msgs/serialize.hpp"

namespace ptg::pteval {

inline constexpr int kOk = 0;
inline constexpr int kUsage = 1;
inline constexpr int kInvalid = 2;
inline constexpr int kBelowGoal = 4;

// Says `message` and where the manual is on stderr; returns kUsage.
int usage(const std::string& message);

// A finite number, or std::invalid_argument naming `what` (an option, a sweep value).
double parse_number(const std::string& text, const std::string& what);

// A command's arguments: positionals, and --name value options (repeatable).
struct Args {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> options;

  std::optional<std::string> get(const std::string& name) const {
    const auto it = options.find(name);
    if (it == options.end()) return std::nullopt;
    return it->second;
  }
  std::string text(const std::string& name, const std::string& fallback = {}) const {
    return get(name).value_or(fallback);
  }
  double number(const std::string& name, double fallback) const {
    const auto v = get(name);
    return v ? parse_number(*v, "--" + name) : fallback;
  }
  std::vector<double> numbers(const std::string& name) const {
    std::vector<double> out;
    for (auto [it, end] = options.equal_range(name); it != end; ++it) {
      out.push_back(parse_number(it->second, "--" + name));
    }
    return out;
  }
};

// Positionals and the --options named in `known` of args[from...]; std::invalid_argument for
// an unknown option or one without a value.
Args parse(const std::vector<std::string>& args, std::size_t from,
           const std::set<std::string>& known);

// Every message of a recording, decoded by the caller per schema ("ptg::msg::Tracks").
struct Recording {
  explicit Recording(std::string path) : file(std::move(path)) {}

  std::string file;
  std::map<std::string, std::string> topic_types;  // topic -> schema name
  std::uint64_t malformed = 0;

  using Handler = std::function<void(const std::string& topic, std::span<const std::byte>)>;
  // A complete file lists its channels in its summary; only a cut one needs a pass to find them.
  void learn_topics() {
    ptg::record::McapCursor cursor(file);
    if (!cursor.summary()) {
      while (cursor.next()) {
      }
    }
    for (const auto& [id, channel] : cursor.channels()) {
      const auto schema = cursor.schemas().find(channel.schema_id);
      if (schema != cursor.schemas().end()) topic_types[channel.topic] = schema->second.name;
    }
  }

  void each(const Handler& handler) {
    ptg::record::McapCursor cursor(file);
    while (const auto m = cursor.next()) {
      const auto& channel = cursor.channels().at(m->channel_id);
      const auto schema = cursor.schemas().find(channel.schema_id);
      if (schema == cursor.schemas().end()) continue;
      topic_types[channel.topic] = schema->second.name;
      try {
        handler(channel.topic, m->payload);
      } catch (const ptg::msgs::MalformedMessage&) {
        ++malformed;
      }
    }
  }

  // Every topic of `type` ("Tracks"), in name order.
  std::vector<std::string> topics_of(const std::string& type) {
    if (topic_types.empty()) learn_topics();
    std::vector<std::string> found;
    for (const auto& [topic, t] : topic_types) {
      if (t == "ptg::msg::" + type) found.push_back(topic);
    }
    return found;
  }

  // The topic to read for `type`: the one asked for, else the only one of that type.
  std::string topic_for(const std::string& type, const std::string& asked) {
    const auto found = topics_of(type);
    if (!asked.empty()) {
      if (std::find(found.begin(), found.end(), asked) == found.end()) {
        throw std::invalid_argument(file + ": no " + type + " topic '" + asked + "'" +
                                    (found.empty() ? "" : " (there is '" + found[0] + "')"));
      }
      return asked;
    }
    if (found.size() == 1) return found[0];
    if (found.empty()) throw std::invalid_argument(file + ": no " + type + " topic recorded");
    std::string list;
    for (const auto& t : found) list += " " + t;
    throw std::invalid_argument(file + ": several " + type + " topics (" + list.substr(1) +
                                "): name one");
  }
};

template <class T>
T decode(std::span<const std::byte> payload) {
  T m;
  ptg::msgs::deserialize(payload, m);
  return m;
}

// Writes `text` to `path`; false, said on stderr, when it cannot.
bool write_file(const std::string& path, const std::string& text);

// A figure for the tables: `digits` decimals, "-" when there is none (NaN).
std::string fixed(double value, int digits);

std::string number_text(double value);

// The commands: a parsed command line in, an exit status out.
int tracks_command(const Args& a);
int flow_command(const Args& a);
int detections_command(const Args& a);
int masks_command(const Args& a);
int poses_command(const Args& a);
int em_command(const Args& a);
int sweep_command(const Args& a);
int tof_command(const Args& a);

}  // namespace ptg::pteval
