// pteval's shared pieces: usage errors, reading a recording, and the commands (tracks.cpp,
// poses.cpp, tof.cpp; main.cpp dispatches; their option tables are in command_line.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "components/record/core/mcap.hpp"
#include "idl/msgs/serialize.hpp"
#include "tools/cli/exit_codes.hpp"
#include "tools/cli/options.hpp"
#include "tools/pteval/command_line.hpp"

namespace ptg::pteval {

namespace exit_status = cli::exit_status;

// "pteval: COMMAND: WHAT" and the pointer to the command's page (`command` empty: "pteval: WHAT"
// and the manual) on stderr; returns the usage exit status.
int usage(const std::string& command, const std::string& what);

// A finite number, or std::invalid_argument naming `what` (a sweep value, a delay of a list).
double parse_number(const std::string& text, const std::string& what);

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
bool write_file(const std::filesystem::path& path, const std::string& text);

// A figure for the tables: `digits` decimals, "-" when there is none (NaN).
std::string fixed(double value, int digits);

std::string number_text(double value);

// The commands: the command line parsed by their table in, an exit status out.
int tracks_command(const TracksOptions& options, const cli::ParsedArgs& args);
int flow_command(const FlowOptions& options, const cli::ParsedArgs& args);
int detections_command(const DetectionsOptions& options, const cli::ParsedArgs& args);
int masks_command(const MasksOptions& options, const cli::ParsedArgs& args);
int poses_command(const PosesOptions& options, const cli::ParsedArgs& args);
int em_command(const EmOptions& options, const cli::ParsedArgs& args);
int sweep_command(const SweepOptions& options, const cli::ParsedArgs& args);
int tof_command(const TofOptions& options, const cli::ParsedArgs& args);

}  // namespace ptg::pteval
