// What the runtime does with a message it only knows by its catalog name: size it, read its
// stamp, and bind it to DDS. One entry per topic type of the catalog, built from the generated
// type list, so a port's type string becomes typed DDS entities without a hand-kept switch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <typeindex>

#include "graph/dds/participant.hpp"

namespace ptg::runtime {

using SharedAny = std::shared_ptr<const void>;

// A DDS writer or reader of some type; destroying it removes the entity.
class ErasedWriter {
 public:
  virtual ~ErasedWriter() = default;
  virtual bool write(const SharedAny& message) = 0;
  virtual std::size_t matched_readers() const = 0;
};
class ErasedReader {
 public:
  virtual ~ErasedReader() = default;
  virtual std::size_t matched_writers() const = 0;
};

// Receives a copy of each sample, owned by the shared pointer.
using ErasedSampleHandler = std::function<void(SharedAny, const dds::SampleMeta&)>;

struct TypeOps {
  std::string name;  // short catalog name, "Detections"
  std::type_index type = typeid(void);
  std::size_t (*serialized_size)(const void* message) = nullptr;
  std::int64_t (*stamp_ns)(const void* message) = nullptr;
  std::function<std::unique_ptr<ErasedWriter>(dds::Participant&, const std::string& topic,
                                              const dds::TopicQos&)>
      make_writer;
  std::function<std::unique_ptr<ErasedReader>(dds::Participant&, const std::string& topic,
                                              const dds::TopicQos&, ErasedSampleHandler)>
      make_reader;
};

// nullptr for a name that is not a topic type of the catalog.
const TypeOps* find_type_ops(std::string_view short_name);

}  // namespace ptg::runtime
