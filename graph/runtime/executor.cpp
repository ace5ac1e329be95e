#include "graph/runtime/executor.hpp"

namespace ptg::runtime {

ThreadPool::ThreadPool(std::size_t threads) {
  if (threads == 0) threads = std::max(1U, std::thread::hardware_concurrency());
  workers_.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::post(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void ThreadPool::work() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, and everything queued has run
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();
  }
}

void Strand::post(std::function<void()> task) {
  bool schedule = false;
  {
    std::lock_guard lock(mutex_);
    tasks_.push_back(std::move(task));
    if (!scheduled_) scheduled_ = schedule = true;
  }
  if (schedule) pool_.post([self = shared_from_this()] { self->run_batch(); });
}

bool Strand::try_run_here(std::function<void()>& task) {
  {
    std::lock_guard lock(mutex_);
    if (scheduled_ || !tasks_.empty()) return false;
    scheduled_ = true;
  }
  task();
  bool more = false;
  {
    std::lock_guard lock(mutex_);
    more = !tasks_.empty();
    if (!more) scheduled_ = false;
  }
  if (more) pool_.post([self = shared_from_this()] { self->run_batch(); });
  return true;
}

void Strand::run_batch() {
  for (int i = 0; i < kBatch; ++i) {
    std::function<void()> task;
    {
      std::lock_guard lock(mutex_);
      if (tasks_.empty()) {
        scheduled_ = false;
        return;
      }
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();  // tasks handle their own exceptions (InputPort does)
  }
  bool more = false;
  {
    std::lock_guard lock(mutex_);
    more = !tasks_.empty();
    if (!more) scheduled_ = false;
  }
  if (more) pool_.post([self = shared_from_this()] { self->run_batch(); });
}

}  // namespace ptg::runtime
