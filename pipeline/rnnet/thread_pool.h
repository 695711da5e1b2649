// A fixed set of worker threads that split index ranges (rows of an output) between them.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace rig::rnnet {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  // threads >= 1; the calling thread is one of them
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  // Calls body(begin, end) on disjoint contiguous ranges covering [0, count) and returns when
  // all are done. Ranges are claimed dynamically (a few per thread), so a worker that the OS
  // has not scheduled yet never holds the caller up: the caller takes the remaining ranges.
  // An exception from a body is rethrown here. workPerItem (rough operations per index)
  // keeps small jobs on the calling thread: waking workers costs more than it saves there.
  void parallelFor(int count, const std::function<void(int begin, int end)>& body,
                   double workPerItem = 1e9);

 private:
  struct Job;
  void workerLoop();
  static void work(Job& job);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::shared_ptr<Job> job_;
  long generation_ = 0;
  bool stop_ = false;
};

}  // namespace rig::rnnet
