#include "thread_pool.hpp"

namespace drillsim::host {

ThreadPool::ThreadPool(std::size_t threads) {
  for (std::size_t i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::drain(const std::function<void(std::size_t)>* job, std::size_t count) {
  if (job == nullptr) return;
  for (std::size_t i = next_.fetch_add(1); i < count; i = next_.fetch_add(1)) (*job)(i);
}

void ThreadPool::work() {
  std::size_t seen = 0;
  while (true) {
    const std::function<void(std::size_t)>* job = nullptr;
    std::size_t count = 0;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      job = job_;  // taken under the lock: a late wake-up after run() returned sees null and does nothing
      count = count_;
      ++active_;
    }
    drain(job, count);
    {
      std::lock_guard lock(mutex_);
      --active_;
    }
    done_.notify_all();
  }
}

void ThreadPool::run(std::size_t count, const std::function<void(std::size_t)>& item) {
  if (count == 0) return;
  if (workers_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) item(i);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &item;
    count_ = count;
    next_.store(0);
    ++generation_;
  }
  wake_.notify_all();
  drain(&item, count);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return active_ == 0 && next_.load() >= count_; });
  job_ = nullptr;
}

}  // namespace drillsim::host
