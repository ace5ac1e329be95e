// In-process delivery (DESIGN section 4): a topic whose writer and readers share a process is
// delivered as one immutable shared message to every reader's input port, with no
// serialisation and no copy per reader.
#pragma once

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
  // Throws std::invalid_argument when the topic already carries another type.
  template <class T>
  void subscribe(const std::string& topic, std::shared_ptr<InputPort<Shared<T>>> port) {
    std::lock_guard lock(mutex_);
    auto& entry = entry_for<T>(topic);
    entry.deliver.push_back([port](const std::shared_ptr<const void>& m) {
      port->deliver(std::static_pointer_cast<const T>(m));
    });
  }

  // Returns how many readers the message was handed to.
  template <class T>
  std::size_t publish(const std::string& topic, Shared<T> message) {
    std::vector<std::function<void(const std::shared_ptr<const void>&)>> readers;
    {
      std::lock_guard lock(mutex_);
      readers = entry_for<T>(topic).deliver;
    }
    const std::shared_ptr<const void> erased = std::move(message);
    for (const auto& deliver : readers) deliver(erased);
    return readers.size();
  }

 private:
  struct Entry {
    std::type_index type = typeid(void);
    std::vector<std::function<void(const std::shared_ptr<const void>&)>> deliver;
  };

  template <class T>
  Entry& entry_for(const std::string& topic) {
    auto [it, inserted] = topics_.try_emplace(topic);
    if (inserted) {
      it->second.type = typeid(T);
    } else if (it->second.type != std::type_index(typeid(T))) {
      throw std::invalid_argument("in-process topic '" + topic + "' already carries another type");
    }
    return it->second;
  }

  std::mutex mutex_;
  std::map<std::string, Entry> topics_;
};

}  // namespace ptg::runtime
