// A fixed pool of worker threads. Work is split into items claimed through an atomic counter, so
// which thread runs an item never affects what the item computes.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace drillsim::host {

class ThreadPool {
 public:
  explicit ThreadPool(std::size_t threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  [[nodiscard]] std::size_t size() const noexcept { return workers_.size() + 1; }

  /// Calls item(i) for every i in [0, count), on all threads including the caller; returns when done.
  /// `item` must not throw.
  void run(std::size_t count, const std::function<void(std::size_t)>& item);

 private:
  void work();
  void drain(const std::function<void(std::size_t)>* job, std::size_t count);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::size_t active_ = 0;
  std::size_t generation_ = 0;
  bool stopping_ = false;
};

}  // namespace drillsim::host
