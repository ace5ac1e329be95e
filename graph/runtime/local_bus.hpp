// In-process delivery (DESIGN section 4): a topic whose writer and readers share a process is
// delivered as one immutable shared message to every reader's input port, with no
// serialisation and no copy per reader.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <vector>

#include "graph/runtime/executor.hpp"

namespace ptg::runtime {

template <class T>
using Shared = std::shared_ptr<const T>;

class LocalBus {
 public:
  using SharedAny = std::shared_ptr<const void>;
  using Deliver = std::function<void(const SharedAny&)>;

  // Throws std::invalid_argument when the topic already carries another type.
  template <class T>
  void subscribe(const std::string& topic, std::shared_ptr<InputPort<Shared<T>>> port) {
    subscribe(topic, typeid(T),
              [port](const SharedAny& m) { port->deliver(std::static_pointer_cast<const T>(m)); });
  }
  void subscribe(const std::string& topic, std::type_index type, Deliver deliver) {
    std::lock_guard lock(mutex_);
    auto& entry = entry_for(topic, type);
    // Copy on write: a publish in flight keeps iterating the list it took.
    auto readers = std::make_shared<std::vector<Deliver>>(*entry.deliver);
    readers->push_back(std::move(deliver));
    entry.deliver = std::move(readers);
  }

  // Returns how many readers the message was handed to.
  template <class T>
  std::size_t publish(const std::string& topic, Shared<T> message) {
    return publish(topic, typeid(T), std::move(message));
  }
  std::size_t publish(const std::string& topic, std::type_index type, const SharedAny& message) {
    std::shared_ptr<const std::vector<Deliver>> readers;
    {
      std::lock_guard lock(mutex_);
      readers = entry_for(topic, type).deliver;
    }
    for (const auto& deliver : *readers) deliver(message);
    return readers->size();
  }

 private:
  struct Entry {
    std::type_index type = typeid(void);
    std::shared_ptr<const std::vector<Deliver>> deliver =
        std::make_shared<const std::vector<Deliver>>();
  };

  Entry& entry_for(const std::string& topic, std::type_index type) {
    auto [it, inserted] = topics_.try_emplace(topic);
    if (inserted) {
      it->second.type = type;
    } else if (it->second.type != type) {
      throw std::invalid_argument("in-process topic '" + topic + "' already carries another type");
    }
    return it->second;
  }

  std::mutex mutex_;
  std::map<std::string, Entry> topics_;
};

}  // namespace ptg::runtime
