// Copies a recording message by message, letting a test change the payloads of one topic (to
// break frames the way a faulty camera or network would) and keep every other message as is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "components/record/core/mcap.hpp"

namespace ptg::testing {

// `edit(k, payload)` is called for the k-th message (from 0) of `topic` and returns its new
// payload. Only the first `keep` messages of `topic` are copied: a live recording's length
// depends on how fast the machine stopped it.
inline void rewrite_recording(
    const std::filesystem::path& in, const std::filesystem::path& out, const std::string& topic,
    const std::function<std::vector<std::byte>(int, const std::vector<std::byte>&)>& edit,
    int keep = std::numeric_limits<int>::max()) {
  const auto contents = record::McapReader().read_all(in);
  record::McapWriter writer(out);
  std::map<std::uint16_t, std::uint16_t> schema_of, channel_of;
  for (const auto& s : contents.schemas)
    schema_of[s.id] = writer.add_schema(s.name, s.encoding, s.data);
  std::map<std::uint16_t, std::string> topic_of;
  for (const auto& c : contents.channels) {
    channel_of[c.id] = writer.add_channel(schema_of[c.schema_id], c.topic, c.message_encoding);
    topic_of[c.id] = c.topic;
  }
  int k = 0;
  for (const auto& m : contents.messages) {
    if (topic_of[m.channel_id] != topic) {
      writer.write(channel_of[m.channel_id], m.log_time_ns, m.publish_time_ns, m.payload);
    } else if (k < keep) {
      writer.write(channel_of[m.channel_id], m.log_time_ns, m.publish_time_ns,
                   edit(k++, m.payload));
    }
  }
  writer.close();
}

}  // namespace ptg::testing
