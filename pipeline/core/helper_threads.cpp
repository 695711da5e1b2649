#include "pipeline/core/helper_threads.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace rig::detail {
namespace {

constexpr int kMaxHelpers = 64;

class HelperPool {
 public:
  ~HelperPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& thread : threads_) thread.join();
  }

  void post(int helpers, const std::function<void()>& task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const size_t wanted = static_cast<size_t>(std::min(helpers, kMaxHelpers));
      while (threads_.size() < wanted) threads_.emplace_back([this] { loop(); });
      for (int i = 0; i < helpers; ++i) tasks_.push_back(task);
    }
    wake_.notify_all();
  }

  int threads() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(threads_.size());
  }

 private:
  void loop() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !tasks_.empty(); });
        if (stop_) return;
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
  bool stop_ = false;
};

HelperPool& pool() {
  static HelperPool instance;
  return instance;
}

// One call's helpers: they run `work` only while the call is open, and the call waits for those
// that did before it returns (so `work` and what it refers to outlive every run of it).
struct Call {
  std::mutex mutex;
  std::condition_variable idle;
  const std::function<void()>* work = nullptr;
  int running = 0;
  bool closed = false;
};

}  // namespace

void runWithHelpers(int helpers, const std::function<void()>& work) {
  if (helpers <= 0) {
    work();
    return;
  }
  auto call = std::make_shared<Call>();
  call->work = &work;
  pool().post(helpers, [call] {
    {
      std::lock_guard<std::mutex> lock(call->mutex);
      if (call->closed) return;
      ++call->running;
    }
    (*call->work)();
    {
      std::lock_guard<std::mutex> lock(call->mutex);
      --call->running;
    }
    call->idle.notify_all();
  });
  work();
  std::unique_lock<std::mutex> lock(call->mutex);
  call->closed = true;
  call->idle.wait(lock, [&] { return call->running == 0; });
}

int helperThreadCount() {
  return pool().threads();
}

}  // namespace rig::detail
