// The recorder: any topics of the graph into one MCAP file, each message as its CDR bytes (what
// DDS carries) with the catalog's OMG IDL as schema, so that standard robotics viewers open it.
// It runs on the host that produces the data: images are written where they are made.
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>
#include <tuple>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "components/record/ports.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/plain.h"
#include "idl/fastdds/sensors.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/schema.hpp"
#include "idl/msgs/serialize.hpp"
#include "idl/reflect.hpp"

namespace ptg::component {
namespace {

class Recorder final : public Component {
 public:
  explicit Recorder(Setup& setup)
      : file_(checked_path(setup.params().text("file"), setup.params().flag("overwrite"))),
        writer_(std::make_unique<record::McapWriter>(
            file_, record::McapWriterOptions{
                       static_cast<std::size_t>(setup.params().integer("chunk_kib")) * 1024, "",
                       "ptgraph"})) {
    register_all(setup, static_cast<msgs::reflect::TopicTypes*>(nullptr));
  }

  void stop(Context& ctx) override {
    writer_->close();
    ctx.log(LogLevel::kInfo, "recorded " + std::to_string(writer_->messages_written()) +
                                 " messages on " + std::to_string(channels_) + " topics to " +
                                 file_.string() + " (" +
                                 std::to_string(writer_->bytes_written() / 1000000) + " MB)" +
                                 (failed_ > 0 ? ", " + std::to_string(failed_) + " lost" : ""));
  }

 private:
  static std::filesystem::path checked_path(const std::string& file, bool overwrite) {
    std::error_code ec;
    if (!overwrite && std::filesystem::exists(file, ec)) {
      throw std::runtime_error("recording " + file +
                               " exists: refusing to overwrite it (set overwrite: true)");
    }
    const auto parent = std::filesystem::path(file).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    return file;
  }

  template <class... T>
  void register_all(Setup& setup, std::tuple<T...>* /*types*/) {
    (register_port<T>(setup), ...);
  }

  template <class T>
  void register_port(Setup& setup) {
    const std::string type(port_type_name<T>());
    const auto port = record::port_name(type);
    const auto topic = setup.input_topic(port);
    if (topic.empty()) return;
    const auto& schema = msgs::catalog_idl_schema();
    const auto schema_id =
        writer_->add_schema(msgs::schema_name(type), "omgidl",
                            std::as_bytes(std::span<const char>(schema.data(), schema.size())));
    const auto channel = writer_->add_channel(
        schema_id, topic, "cdr", {{"ptgraph.type", type}, {"ptgraph.recorder", setup.name()}});
    ++channels_;
    setup.on<T>(port, [this, channel](const T& m, Context& ctx) {
      try {
        const auto bytes = msgs::serialize(m);
        writer_->write(channel, static_cast<std::uint64_t>(ctx.now_ns()),
                       static_cast<std::uint64_t>(m.header().stamp_ns()), bytes);
      } catch (const std::exception& e) {
        // A full disk must not stop the graph: counted, and said once.
        if (failed_++ == 0) ctx.log(LogLevel::kError, "cannot record: " + std::string(e.what()));
      }
    });
  }

  std::filesystem::path file_;
  std::unique_ptr<record::McapWriter> writer_;
  std::size_t channels_ = 0;
  std::uint64_t failed_ = 0;
};

template <class... T>
void add_inputs(Contract& c, std::tuple<T...>* /*types*/) {
  (c.optional_input(record::port_name(port_type_name<T>()), std::string(port_type_name<T>()),
                    "recorded as its topic"),
   ...);
}

Contract sink_record() {
  Contract c("sink.record", "records topics into an MCAP file (CDR payloads, OMG IDL schemas)");
  add_inputs(c, static_cast<msgs::reflect::TopicTypes*>(nullptr));
  return c
      .required_param("file", ParamKind::kString, "",
                      "the .mcap file to write (its folder is created)")
      .param("overwrite", false, "replace an existing file (default: refuse to start)")
      .param("chunk_kib", std::int64_t{1024}, "KiB", {16, 1048576},
             "chunk size: a crash loses at most the open chunk")
      .implementation<Recorder>();
}

}  // namespace

PTG_REGISTER_COMPONENT(sink_record)

}  // namespace ptg::component
