// Recordings written by a test the way sink.record writes them, so that a tool reads known
// messages: the catalog's schema names and OMG IDL, CDR payloads, each logged at its stamp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>

#include "components/record/core/mcap.hpp"
#include "idl/msgs/schema.hpp"
#include "idl/msgs/serialize.hpp"
#include "idl/msgs/traits.hpp"

namespace ptg::testing {

class RecordingWriter {
 public:
  explicit RecordingWriter(const std::filesystem::path& path) : writer_(path) {}

  template <class T>
  void write(const std::string& topic, const T& m) {
    auto channel = channels_.find(topic);
    if (channel == channels_.end()) {
      const std::string type(msgs::type_name<T>());
      auto schema = schemas_.find(type);
      if (schema == schemas_.end()) {
        const auto& idl = msgs::catalog_idl_schema();
        schema =
            schemas_
                .emplace(type, writer_.add_schema(
                                   type, "omgidl",
                                   std::as_bytes(std::span<const char>(idl.data(), idl.size()))))
                .first;
      }
      channel = channels_.emplace(topic, writer_.add_channel(schema->second, topic, "cdr")).first;
    }
    const auto stamp = static_cast<std::uint64_t>(m.header().stamp_ns());
    writer_.write(channel->second, stamp, stamp, msgs::serialize(m));
  }
  void close() { writer_.close(); }

 private:
  record::McapWriter writer_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::string, std::uint16_t> channels_;
};

}  // namespace ptg::testing
