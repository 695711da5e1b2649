// A set of threads taking tasks from one queue, in order: rigd's capture worker (one thread)
// and the helpers of rig::parallelRanges (helper_threads.h) both run on it.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rig {

class TaskThreads {
 public:
  TaskThreads() = default;
  ~TaskThreads() { stop(); }
  TaskThreads(const TaskThreads&) = delete;
  TaskThreads& operator=(const TaskThreads&) = delete;

  // Starts threads until there are `count` (after stop(), the set starts afresh).
  void grow(size_t count) {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = false;
    while (threads_.size() < count) threads_.emplace_back([this] { run(); });
  }
  void submit(std::function<void()> task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(std::move(task));
    }
    wake_.notify_one();
  }
  // Finishes the tasks under way, drops the rest, joins the threads.
  void stop() {
    std::vector<std::thread> joining;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      tasks_.clear();
      joining.swap(threads_);
    }
    wake_.notify_all();
    for (auto& thread : joining) thread.join();
  }
  size_t threadCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return threads_.size();
  }

 private:
  void run() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
        if (stopping_) return;
        task = std::move(tasks_.front());
        tasks_.pop_front();
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  bool stopping_ = false;
};

}  // namespace rig
