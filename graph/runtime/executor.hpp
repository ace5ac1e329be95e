// Execution for the runtime: a thread pool sized to the cores, strands that run one
// component's callbacks one at a time and in order, and input ports whose bounded queues drop
// the oldest message when the component is slower than its input, counting every drop. A slow
// component never blocks a fast one: it only loses its own oldest inputs.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace ptg::runtime {

class ThreadPool {
 public:
  // 0: one thread per core (std::thread::hardware_concurrency, at least 1).
  explicit ThreadPool(std::size_t threads = 0);
  ~ThreadPool();  // finishes the queued jobs, then joins
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  void post(std::function<void()> job);
  std::size_t threads() const { return workers_.size(); }

 private:
  void work();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

// Tasks posted to one strand run one at a time, in the order posted, on the pool's threads.
// A strand hands its thread back after a few tasks so that one busy strand cannot starve others.
class Strand : public std::enable_shared_from_this<Strand> {
 public:
  static std::shared_ptr<Strand> create(ThreadPool& pool) {
    return std::shared_ptr<Strand>(new Strand(pool));
  }
  void post(std::function<void()> task);
  // Runs `task` on the calling thread if the strand is idle (nothing running, nothing queued),
  // holding the strand meanwhile; false, with `task` untouched, otherwise.
  bool try_run_here(std::function<void()>& task);

 private:
  explicit Strand(ThreadPool& pool) : pool_(pool) {}
  void run_batch();

  static constexpr int kBatch = 8;
  ThreadPool& pool_;
  std::mutex mutex_;
  std::deque<std::function<void()>> tasks_;
  bool scheduled_ = false;
};

// Which message a full input queue loses: the oldest queued one (the default: a late frame is
// worth less than a new one), or the new one (keep what is queued, e.g. a command stream).
enum class DropPolicy { kOldest, kNewest };

struct PortCounters {
  std::uint64_t received = 0;  // messages offered to the port
  std::uint64_t handled = 0;   // messages the handler returned from
  std::uint64_t dropped = 0;   // messages lost because the queue was full
  std::uint64_t failed = 0;    // messages whose handler threw
};

// An input port of a component: a queue of at most `depth` messages, drained on the
// component's strand. Messages are shared and immutable: readers in one process share one copy.
template <class Message>
class InputPort : public std::enable_shared_from_this<InputPort<Message>> {
 public:
  using Handler = std::function<void(const Message&)>;
  using ErrorHandler = std::function<void(const std::string& what)>;

  // `run_inline`: the handler is short and never blocks, so a message that finds the port and
  // the strand idle is handled on the delivering thread, saving the hand-over to the pool (tens
  // of microseconds when a worker must be woken). Strand exclusivity and order still hold.
  static std::shared_ptr<InputPort> create(std::shared_ptr<Strand> strand, std::size_t depth,
                                           Handler handler, ErrorHandler on_error = {},
                                           DropPolicy policy = DropPolicy::kOldest,
                                           bool run_inline = false) {
    return std::shared_ptr<InputPort>(new InputPort(std::move(strand), depth, std::move(handler),
                                                    std::move(on_error), policy, run_inline));
  }

  // Never blocks: when the queue is full, the oldest message (or with DropPolicy::kNewest this
  // one) is dropped and counted.
  void deliver(Message message) {
    bool schedule = false;
    bool here = false;
    {
      std::lock_guard lock(mutex_);
      ++counters_.received;
      if (inline_ && !paused_ && !drain_scheduled_ && queue_.empty()) {
        drain_scheduled_ = here = true;  // later messages queue behind this one
      } else {
        if (queue_.size() >= depth_) {
          ++counters_.dropped;
          if (policy_ == DropPolicy::kNewest) return;
          queue_.pop_front();
        }
        queue_.push_back(std::move(message));
        if (!drain_scheduled_ && !paused_) drain_scheduled_ = schedule = true;
      }
    }
    if (here) {
      std::function<void()> task = [self = this->shared_from_this(), m = std::move(message)] {
        self->handle(m);
        self->continue_draining();
      };
      if (!strand_->try_run_here(task)) strand_->post(std::move(task));
      return;
    }
    if (schedule) post_drain();
  }

  // A paused port queues (within its depth) but hands nothing to the component: messages that
  // arrive before the component has started wait for it instead of being lost.
  void pause() {
    std::lock_guard lock(mutex_);
    paused_ = true;
  }
  void resume() {
    bool schedule = false;
    {
      std::lock_guard lock(mutex_);
      paused_ = false;
      if (!queue_.empty() && !drain_scheduled_) drain_scheduled_ = schedule = true;
    }
    if (schedule) post_drain();
  }

  PortCounters counters() const {
    std::lock_guard lock(mutex_);
    return counters_;
  }
  // Messages waiting, and whether a drain task is still due (a stop waits for both to clear).
  bool idle() const {
    std::lock_guard lock(mutex_);
    return queue_.empty() && !drain_scheduled_;
  }

 private:
  InputPort(std::shared_ptr<Strand> strand, std::size_t depth, Handler handler,
            ErrorHandler on_error, DropPolicy policy, bool run_inline)
      : strand_(std::move(strand)),
        depth_(depth == 0 ? 1 : depth),
        policy_(policy),
        inline_(run_inline),
        handler_(std::move(handler)),
        on_error_(std::move(on_error)) {}

  // One message per strand task, so that the component's other ports take turns with this one.
  void post_drain() {
    strand_->post([self = this->shared_from_this()] { self->drain_one(); });
  }

  void drain_one() {
    std::optional<Message> message;
    {
      std::lock_guard lock(mutex_);
      if (queue_.empty()) {
        drain_scheduled_ = false;
        return;
      }
      message.emplace(std::move(queue_.front()));
      queue_.pop_front();
    }
    handle(*message);
    continue_draining();
  }

  void handle(const Message& message) {
    bool ok = true;
    try {
      handler_(message);
    } catch (const std::exception& e) {
      ok = false;
      if (on_error_) on_error_(e.what());
    } catch (...) {
      ok = false;
      if (on_error_) on_error_("unknown exception");
    }
    std::lock_guard lock(mutex_);
    ++(ok ? counters_.handled : counters_.failed);
  }

  void continue_draining() {
    bool more = false;
    {
      std::lock_guard lock(mutex_);
      more = !queue_.empty() && !paused_;
      if (!more) drain_scheduled_ = false;
    }
    if (more) post_drain();
  }

  std::shared_ptr<Strand> strand_;
  const std::size_t depth_;
  const DropPolicy policy_;
  const bool inline_;
  Handler handler_;
  ErrorHandler on_error_;
  mutable std::mutex mutex_;
  std::deque<Message> queue_;
  bool drain_scheduled_ = false;
  bool paused_ = false;
  PortCounters counters_;
};

}  // namespace ptg::runtime
