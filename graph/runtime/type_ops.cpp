// The one translation unit that instantiates DDS writers and readers for every catalog type.
#include "graph/runtime/type_ops.hpp"

#include <map>
#include <tuple>

#include "idl/msgs/header.hpp"
#include "idl/msgs/serialize.hpp"

namespace ptg::runtime {

namespace {

template <class T>
class TypedWriter final : public ErasedWriter {
 public:
  explicit TypedWriter(dds::Writer<T> writer) : writer_(std::move(writer)) {}
  bool write(const SharedAny& message) override {
    return writer_.write(*static_cast<const T*>(message.get()));
  }
  std::size_t matched_readers() const override { return writer_.matched_readers(); }

 private:
  dds::Writer<T> writer_;
};

template <class T>
class TypedReader final : public ErasedReader {
 public:
  explicit TypedReader(dds::Reader<T> reader) : reader_(std::move(reader)) {}
  std::size_t matched_writers() const override { return reader_.matched_writers(); }

 private:
  dds::Reader<T> reader_;
};

template <class T>
TypeOps ops_for() {
  TypeOps ops;
  ops.name = std::string(msgs::short_type_name(msgs::type_name<T>()));
  ops.type = typeid(T);
  ops.serialized_size = [](const void* m) {
    return msgs::serialized_size(*static_cast<const T*>(m));
  };
  ops.stamp_ns = [](const void* m) { return msgs::stamp_ns(*static_cast<const T*>(m)); };
  ops.make_writer = [](dds::Participant& p, const std::string& topic, const dds::TopicQos& qos) {
    return std::unique_ptr<ErasedWriter>(
        std::make_unique<TypedWriter<T>>(p.make_writer<T>(topic, qos)));
  };
  ops.make_reader = [](dds::Participant& p, const std::string& topic, const dds::TopicQos& qos,
                       ErasedSampleHandler handler) {
    auto reader = p.make_reader<T>(
        topic, qos, [h = std::move(handler)](const T& sample, const dds::SampleMeta& meta) {
          if (meta.from_this_participant) return;
          h(std::make_shared<const T>(sample), meta);
        });
    return std::unique_ptr<ErasedReader>(std::make_unique<TypedReader<T>>(std::move(reader)));
  };
  return ops;
}

template <class... T>
std::map<std::string, TypeOps, std::less<>> table_of(std::tuple<T...>* /*types*/) {
  std::map<std::string, TypeOps, std::less<>> table;
  (table.emplace(ops_for<T>().name, ops_for<T>()), ...);
  return table;
}

}  // namespace

const TypeOps* find_type_ops(std::string_view short_name) {
  static const auto table = table_of(static_cast<msgs::reflect::TopicTypes*>(nullptr));
  const auto it = table.find(short_name);
  return it == table.end() ? nullptr : &it->second;
}

}  // namespace ptg::runtime
